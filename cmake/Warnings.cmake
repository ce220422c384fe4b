# microsteer_target_defaults(<target>): the warning set every target of ours builds with.
function(microsteer_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 reports impossible overlaps inside std::string assignment (GCC bug 105329).
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(MICROSTEER_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
