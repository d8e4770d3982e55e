# The only part that knows the command line.
#
# granlc_cli_driver: the front end (argument parsing, TOML config, the command registry,
# output file handling), a library so that tests can drive it with test-only commands.
file(GLOB GRANLC_CLI_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/driver/*.cpp)
add_library(granlc_cli_driver STATIC ${GRANLC_CLI_DRIVER_SOURCES})
target_link_libraries(granlc_cli_driver
  PUBLIC granlc_io granlc_core nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt granlc_warnings)

# The executable: main.cpp and every command (cli/*Command.cpp, each registering itself
# with GRANLC_REGISTER_COMMAND). Keep the commands here, not in a library, so that the
# linker never drops their registrars.
file(GLOB GRANLC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(granlc ${GRANLC_CLI_SOURCES})
target_link_libraries(granlc PRIVATE granlc_cli_driver granlc_solver granlc_dem granlc_stats granlc_io granlc_core
                      CLI11::CLI11 tomlplusplus::tomlplusplus fmt::fmt granlc_warnings)
# build/granlc, not build/cli/granlc (the README and scripts use that path).
set_target_properties(granlc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
