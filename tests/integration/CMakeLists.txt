# Integration tests: whole loops on the simulated world, the CLI as a process, and the
# amplifier emulator over a real pseudo-terminal. One folder per subject.
file(GLOB integration_parts LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${integration_parts})
  get_filename_component(part ${dir} NAME)
  microsteer_wants_tests(integration/${part} wanted)
  if(wanted AND IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
