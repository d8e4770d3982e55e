# Generic statistics shared by dem/ and calibration/: nonlinear least squares (GSL) with
# confidence intervals, the orientational-autocorrelation fit. Knows no physics module.
file(GLOB GRANLC_STATS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granlc_stats STATIC ${GRANLC_STATS_SOURCES})
target_link_libraries(granlc_stats PUBLIC granlc_core Eigen3::Eigen PRIVATE granlc_warnings GSL::gsl)
