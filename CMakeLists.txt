cmake_minimum_required(VERSION 3.25)
project(granlc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANLC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRANLC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GRANLC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(GRANLC_BUILD_PYTHON "Build the granlc Python module when Python 3 and pybind11 are found (docs/python.md)" ON)
# sqrt/floor/… without errno: the compiler inlines them without a library fallback (no other
# effect: granlc never reads errno). No -march=native: it did not speed up the DEM step
# measurably here (docs/lammps.md, "Performance").
add_compile_options(-fno-math-errno)

# ---- dependencies (all Debian 12 packages, see scripts/install-deps.sh) ----
find_package(SUNDIALS 6.4 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(fmt REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI REQUIRED COMPONENTS CXX)  # granlc sweep (cli/SweepCommand.cpp)
find_package(Threads REQUIRED)  # granlc map (map/RegimeMap.cpp)
find_package(ZLIB REQUIRED)  # gzip-compressed trajectories (dem/io/TextLines.cpp)
# The Python module (python/, docs/python.md): optional, skipped with a message when
# Python 3 (interpreter and headers) or pybind11 is missing. Its static libraries are
# linked into a shared module, so everything is then compiled position-independent.
set(GRANLC_PYTHON OFF)
if(GRANLC_BUILD_PYTHON AND GRANLC_SANITIZE)
  # A sanitized module would need the sanitizer runtime preloaded into the interpreter.
  message(STATUS "granlc Python module: skipped (GRANLC_SANITIZE)")
elseif(GRANLC_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(GRANLC_PYTHON ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    message(STATUS "granlc Python module: enabled (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "granlc Python module: skipped (needs Python 3 with headers and pybind11: "
                   "scripts/install-deps.sh)")
  endif()
endif()

# SUNDIALS 6.4 exports only *_shared / *_static targets: give them plain names.
foreach(comp cvode kinsol nvecserial sunlinsolspgmr sunlinsoldense sunmatrixdense
             sunnonlinsolnewton)
  if(NOT TARGET SUNDIALS::${comp})
    add_library(SUNDIALS::${comp} INTERFACE IMPORTED)
    target_link_libraries(SUNDIALS::${comp} INTERFACE SUNDIALS::${comp}_shared)
  endif()
endforeach()
if(NOT TARGET HDF5::HDF5)
  add_library(HDF5::HDF5 INTERFACE IMPORTED)
  target_include_directories(HDF5::HDF5 INTERFACE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(HDF5::HDF5 INTERFACE ${HDF5_LIBRARIES})
  target_compile_definitions(HDF5::HDF5 INTERFACE ${HDF5_DEFINITIONS})
endif()

# ---- common warnings / sanitizers, applied per target ----
add_library(granlc_warnings INTERFACE)
target_compile_options(granlc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(GRANLC_SANITIZE)
  target_compile_options(granlc_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(granlc_warnings INTERFACE -fsanitize=address,undefined)
endif()

configure_file(core/Version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/Version.hpp @ONLY)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(stats)
add_subdirectory(solver)
add_subdirectory(dem)
add_subdirectory(calibration)
add_subdirectory(map)
add_subdirectory(cli)
if(GRANLC_PYTHON)
  add_subdirectory(python)
endif()

if(GRANLC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  add_subdirectory(tests)
endif()
if(GRANLC_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()
