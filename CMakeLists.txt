cmake_minimum_required(VERSION 3.25)
project(microsteer VERSION 0.1.0 LANGUAGES CXX)

# Closed-loop steering of magnetic Janus microrobots. See docs/architecture.md for the layers;
# target_link_libraries below is what enforces them (a forbidden include fails to build).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MICROSTEER_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(MICROSTEER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MICROSTEER_BUILD_GUI "Build the Qt desktop application and its tests" ON)
option(MICROSTEER_BUILD_BENCH "Build the Google Benchmark programs" ON)
# The libFuzzer harnesses of tests/fuzz (scripts/fuzz.sh): clang only, in a build dir of
# their own; only the harnesses and the few libraries they fuzz are meant to be built there.
option(MICROSTEER_FUZZ "Build the libFuzzer harnesses (clang; ASan + UBSan)" OFF)

include(cmake/Warnings.cmake)
if(MICROSTEER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MICROSTEER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MICROSTEER_FUZZ needs clang (libFuzzer), e.g. "
      "-DCMAKE_CXX_COMPILER=clang++-14; this is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(MICROSTEER_SANITIZE)
    message(FATAL_ERROR "MICROSTEER_FUZZ brings its own sanitizers: leave MICROSTEER_SANITIZE off")
  endif()
  # Every library gets the coverage instrumentation libFuzzer steers by; the harness
  # executables add -fsanitize=fuzzer (libFuzzer's main) when they link.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Only these components: highgui would pull Qt5 into the process next to our Qt6.
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio imgcodecs)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
# The gamepad (src/input); here so that tests, which attach virtual pads, can link it too.
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)
# microsteer-cli's front end reads PNG and TIFF itself, so that it starts without OpenCV's
# codec libraries (src/cli/PngTiffReader.h).
find_package(PNG REQUIRED)
find_package(TIFF 4.5 REQUIRED)

configure_file(cmake/Version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/microsteer/core/Version.h)

# The Qt-free core: each part is one STATIC library.
add_subdirectory(src/core)
add_subdirectory(src/vision)
add_subdirectory(src/control)
add_subdirectory(src/coils)
add_subdirectory(src/camera)
add_subdirectory(src/sim)
add_subdirectory(src/record)
add_subdirectory(src/amplifier)
add_subdirectory(src/pipeline)
add_subdirectory(src/input)
add_subdirectory(src/cli)
add_subdirectory(src/emulator)

if(MICROSTEER_BUILD_GUI)
  add_subdirectory(ui)
endif()

enable_testing()
if(MICROSTEER_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(tests)
endif()
if(MICROSTEER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
