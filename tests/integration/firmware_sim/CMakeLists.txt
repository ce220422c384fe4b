# The firmware's own .elf (scripts/build-firmware.sh) on simavr's ATmega2560: protocol v1 over
# its UART code, the lab's PWM registers, both watchdogs, in simulated CPU time. Needs avr-g++
# and libsimavr-dev (both in scripts/deps.sh); without them these tests are left out, said here.
find_program(MICROSTEER_AVR_GXX avr-g++)
find_path(MICROSTEER_SIMAVR_INCLUDE simavr/sim_avr.h)
find_library(MICROSTEER_SIMAVR_LIB simavr)
if(NOT MICROSTEER_AVR_GXX OR NOT MICROSTEER_SIMAVR_INCLUDE OR NOT MICROSTEER_SIMAVR_LIB)
  message(STATUS "firmware_sim tests left out: avr-g++ or libsimavr-dev missing (scripts/deps.sh)")
  return()
endif()

set(firmware_dir ${PROJECT_BINARY_DIR}/firmware)
set(firmware_elf ${firmware_dir}/microsteer_mega.elf)
file(GLOB firmware_inputs CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/firmware/microsteer_mega/*
  ${PROJECT_SOURCE_DIR}/src/amplifier/portable/*
  ${PROJECT_SOURCE_DIR}/include/amplifier/microsteer/amplifier/portable/*)
add_custom_command(OUTPUT ${firmware_elf}
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/build-firmware.sh ${firmware_dir}
  DEPENDS ${firmware_inputs} ${PROJECT_SOURCE_DIR}/scripts/build-firmware.sh
  COMMENT "Building the ATmega2560 firmware (avr-g++)")
add_custom_target(microsteer_firmware_elf DEPENDS ${firmware_elf})

microsteer_add_gtest(microsteer_firmware_sim_tests
  SOURCES FirmwareSimTest.cpp SimulatedMega.cpp
  LIBS microsteer_coils_wire microsteer_coils_interface ${MICROSTEER_SIMAVR_LIB}
  LABELS integration)
target_include_directories(microsteer_firmware_sim_tests SYSTEM PRIVATE
  ${MICROSTEER_SIMAVR_INCLUDE})
target_compile_definitions(microsteer_firmware_sim_tests PRIVATE
  MICROSTEER_FIRMWARE_ELF="${firmware_elf}")
add_dependencies(microsteer_firmware_sim_tests microsteer_firmware_elf)
