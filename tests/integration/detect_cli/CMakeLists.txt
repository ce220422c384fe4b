# Tracking from the user's side: microsteer-cli detect as a process (images, TIFF stacks,
# --auto, --polarity auto, microsteer recordings, the front end and the full executable, the
# front end's PNG/TIFF reader against OpenCV's), the start-up choice of detector settings
# for a new source, and the overlay regions detect masks on annotated videos.
microsteer_add_gtest(microsteer_detect_cli_tests
  SOURCES DetectCliTest.cpp StartupTrackingTest.cpp OverlayFixedRegionsTest.cpp
    PngTiffReaderTest.cpp
  LIBS microsteer_pipeline microsteer_sim microsteer_cli_common opencv_imgcodecs opencv_videoio
  LABELS integration
  TIMEOUT 300)
target_include_directories(microsteer_detect_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(microsteer_detect_cli_tests PRIVATE
  MICROSTEER_CLI_PATH="$<TARGET_FILE:microsteer-cli>"
  MICROSTEER_CLI_FULL_PATH="$<TARGET_FILE:microsteer-cli-full>")
add_dependencies(microsteer_detect_cli_tests microsteer-cli)
