microsteer_add_gtest(microsteer_core_tests
  SOURCES ImageToLabTest.cpp AnglesTest.cpp ThreadPriorityTest.cpp CurrentEncodingTest.cpp
  DeviceEventLogTest.cpp RotatingFieldTest.cpp
  LIBS microsteer_core
  LABELS unit)
