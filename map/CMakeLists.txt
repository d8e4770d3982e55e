# The regime map: the calibrated continuum model solved over an (α, μp) grid by
# continuation (docs/map.md). Uses calibration/ (the table) and solver/; knows no command line.
file(GLOB GRANLC_MAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granlc_map STATIC ${GRANLC_MAP_SOURCES})
target_link_libraries(granlc_map PUBLIC granlc_calibration granlc_solver granlc_io granlc_core
                      PRIVATE granlc_warnings fmt::fmt Threads::Threads)
