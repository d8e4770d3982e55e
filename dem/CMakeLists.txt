# The Discrete Element engine. Knows nothing of solver/, calibration/ or the command line.
# Uses stats/ (orientation order, autocorrelation fit) and io/ (HDF5 checkpoints/output).
file(GLOB_RECURSE GRANLC_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granlc_dem STATIC ${GRANLC_DEM_SOURCES})
target_link_libraries(granlc_dem
  PUBLIC granlc_stats granlc_io granlc_core Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE granlc_warnings ZLIB::ZLIB)
