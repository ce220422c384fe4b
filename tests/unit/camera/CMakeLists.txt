microsteer_add_gtest(microsteer_camera_tests
  SOURCES
    FrameIdUnwrapperTest.cpp
    HardwareClockMapperTest.cpp
    LatestFrameSlotTest.cpp
    PushFrameTargetTest.cpp
    FileSourcesTest.cpp
    ImageSequenceFifoTest.cpp
    OpenCameraSourceTest.cpp
    GenicamSourceTest.cpp
    ListVideoDevicesTest.cpp
  LIBS microsteer_camera
  LABELS unit
  TIMEOUT 60)
target_include_directories(microsteer_camera_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/src/camera)
