# Every bench/bench_*.cpp is one Google Benchmark program (not run by ctest).
file(GLOB GRANLC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${GRANLC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE granlc_map granlc_calibration granlc_solver granlc_dem granlc_stats granlc_io
                        granlc_core benchmark::benchmark granlc_warnings)
  target_compile_definitions(${name} PRIVATE GRANLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
