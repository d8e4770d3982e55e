# Calibration: fits of the continuum closures to DEM output (reads DEM results, produces
# solver parameters). May use solver/ types; solver/ and dem/ never include calibration/.
file(GLOB GRANLC_CALIBRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(GRANLC_CALIBRATION_SOURCES)
  add_library(granlc_calibration STATIC ${GRANLC_CALIBRATION_SOURCES})
  target_link_libraries(granlc_calibration PUBLIC granlc_solver granlc_stats granlc_io granlc_core Eigen3::Eigen
                        PRIVATE granlc_warnings GSL::gsl fmt::fmt)
endif()
