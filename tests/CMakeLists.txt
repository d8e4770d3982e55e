include(GoogleTest)
# Every tests/test_*.cpp is one GoogleTest executable; its tests are discovered by ctest.
# granlc_cli_driver gives tests the command-line front end (runGranlc) and the command
# registry, so a test can define and register its own Command.
file(GLOB GRANLC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${GRANLC_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE granlc_cli_driver granlc_solver granlc_dem granlc_stats granlc_io granlc_core
                        tomlplusplus::tomlplusplus GTest::gtest_main GTest::gmock
                        granlc_warnings)
  if(TARGET granlc_calibration)
    target_link_libraries(${name} PRIVATE granlc_calibration)
  endif()
  target_compile_definitions(${name} PRIVATE GRANLC_BINARY="$<TARGET_FILE:granlc>"
                             GRANLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} granlc)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
