microsteer_add_gtest(microsteer_control_tests SOURCES PaperControllerTest.cpp ClosedLoopTrialsTest
                         .cpp LIBS microsteer_control LABELS unit)
