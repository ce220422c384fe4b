# Google Benchmark programs: speed and memory targets are checked here, never in unit tests.
# Each part adds its own bench_<part>.cpp below; scripts/bench.sh runs them all and prints
# the figures that docs/performance.md reports.
find_package(benchmark REQUIRED)

function(microsteer_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  microsteer_target_defaults(${name})
endfunction()

microsteer_add_benchmark(bench_core SOURCES bench_core.cpp LIBS microsteer_core)
microsteer_add_benchmark(bench_sim SOURCES bench_sim.cpp LIBS microsteer_sim)
microsteer_add_benchmark(bench_camera SOURCES bench_camera.cpp LIBS microsteer_camera)
microsteer_add_benchmark(bench_control SOURCES bench_control.cpp LIBS microsteer_control)
microsteer_add_benchmark(bench_coils_model SOURCES bench_coils_model.cpp LIBS microsteer_coils_model)
# vision: features2d only here, for the SimpleBlobDetector baseline.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d)
microsteer_add_benchmark(bench_vision SOURCES bench_vision.cpp
  LIBS microsteer_vision microsteer_sim opencv_imgcodecs opencv_features2d)
# record: the pipeline's overlay builder draws a real scene for the annotated video, the
# closed loop is the app's load, and OpenCV's videoio is the baseline writer of the same run.
microsteer_add_benchmark(bench_record SOURCES bench_record.cpp
  LIBS microsteer_record microsteer_pipeline opencv_videoio)
# coils: link latency over a real pseudo-terminal (round trip, emergency stop to zero on the wire).
microsteer_add_benchmark(bench_coils_wire SOURCES bench_coils_wire.cpp
  LIBS microsteer_coils microsteer_amplifier)
