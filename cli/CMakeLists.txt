# The only part that knows the command line.
#
# granlc_cli_driver: the front end (argument parsing, TOML config, the command registry,
# output file handling), a library so that tests can drive it with test-only commands.
file(GLOB GRANLC_CLI_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/driver/*.cpp)
add_library(granlc_cli_driver STATIC ${GRANLC_CLI_DRIVER_SOURCES})
target_link_libraries(granlc_cli_driver
  PUBLIC granlc_io granlc_core nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt granlc_warnings)

# granlc_cli_histogram: the measured-histogram inputs of compare-experiment (histogram CSV with
# its repairs, raw angle files and their binning), a library so that tests can call them.
file(GLOB GRANLC_CLI_HISTOGRAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/histogram/*.cpp)
add_library(granlc_cli_histogram STATIC ${GRANLC_CLI_HISTOGRAM_SOURCES})
target_link_libraries(granlc_cli_histogram PUBLIC granlc_core PRIVATE fmt::fmt granlc_warnings)

# granlc_commands: every command (cli/*Command.cpp, each registering itself with
# GRANLC_REGISTER_COMMAND) and its helpers. An object library, not a static one, so that
# the linker never drops the registrars: its objects go whole into the executable and into
# the Python module (python/, the second front end).
file(GLOB GRANLC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/plot/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cpp)
list(REMOVE_ITEM GRANLC_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(granlc_commands OBJECT ${GRANLC_CLI_SOURCES})
add_executable(granlc main.cpp)

# The figure scripts (scripts/plot/*.py) are embedded into the executable, so that `granlc plot`,
# `compare-experiment` and `report` work from build/ without installation
# (cli/plot/EmbeddedScripts.hpp). Editing a script re-runs this configure step.
file(GLOB GRANLC_PLOT_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/plot/*.py)
set(GRANLC_PLOT_SCRIPTS_INC "")
foreach(script ${GRANLC_PLOT_SCRIPTS})
  file(READ ${script} script_text)
  get_filename_component(script_name ${script} NAME)
  string(APPEND GRANLC_PLOT_SCRIPTS_INC "{\"${script_name}\", R\"granlcpy(${script_text})granlcpy\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script})
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedScripts.inc.tmp "${GRANLC_PLOT_SCRIPTS_INC}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/EmbeddedScripts.inc.tmp
               ${PROJECT_BINARY_DIR}/generated/cli/plot/EmbeddedScripts.inc COPYONLY)
target_link_libraries(granlc_commands PUBLIC granlc_cli_driver granlc_cli_histogram granlc_map granlc_calibration granlc_solver granlc_dem
                      granlc_stats granlc_io granlc_core CLI11::CLI11 tomlplusplus::tomlplusplus fmt::fmt MPI::MPI_CXX
                      PRIVATE granlc_warnings)
target_link_libraries(granlc PRIVATE granlc_commands granlc_warnings)
# build/granlc, not build/cli/granlc (the README and scripts use that path).
set_target_properties(granlc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
