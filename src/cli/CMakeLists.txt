# microsteer-cli: headless runner. Uses the pipeline and never Qt.
add_executable(microsteer-cli
  main.cpp
  ArgParser.cpp
  CalibrateCoilsCommand.cpp
)
target_link_libraries(microsteer-cli PRIVATE microsteer_pipeline)
microsteer_target_defaults(microsteer-cli)
