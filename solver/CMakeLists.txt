# The continuum solver. Knows nothing of dem/ or of the command line.
file(GLOB_RECURSE GRANLC_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granlc_solver STATIC ${GRANLC_SOLVER_SOURCES})
target_link_libraries(granlc_solver
  PUBLIC granlc_stats granlc_core Eigen3::Eigen
  PRIVATE granlc_warnings SUNDIALS::cvode SUNDIALS::kinsol SUNDIALS::nvecserial
          SUNDIALS::sunlinsolspgmr SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense
          PkgConfig::FFTW3 GSL::gsl)
