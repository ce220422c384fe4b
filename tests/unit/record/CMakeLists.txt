# The record tests. OverlayBuilder.cpp belongs to the pipeline; it is compiled here too so the
# overlay is tested with the recorder's painter without linking the whole pipeline.
add_executable(microsteer_record_crash_child RecordCrashChild.cpp)
target_link_libraries(microsteer_record_crash_child PRIVATE microsteer_record)
microsteer_target_defaults(microsteer_record_crash_child)

microsteer_add_gtest(microsteer_record_tests
  SOURCES RecorderTest.cpp OverlayTest.cpp CrashSafetyTest.cpp ReplaySourceTest.cpp
          RunAnalysisTest.cpp ${PROJECT_SOURCE_DIR}/src/pipeline/OverlayBuilder.cpp
  LIBS microsteer_record
  LABELS unit
  TIMEOUT 120)
target_compile_definitions(microsteer_record_tests PRIVATE
  MICROSTEER_RECORD_CRASH_CHILD="$<TARGET_FILE:microsteer_record_crash_child>")
add_dependencies(microsteer_record_tests microsteer_record_crash_child)
