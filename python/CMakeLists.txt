# The granlc Python module (docs/python.md): a package `granlc` made of the pure-Python
# front (python/granlc/*.py, copied) and the compiled part `granlc._granlc` (python/*.cpp),
# laid out in build/python/granlc so that PYTHONPATH=build/python imports it from the build
# tree. `cmake --install` puts the same package into GRANLC_PYTHON_INSTALL_DIR.
file(GLOB GRANLC_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation (its link is long and chatty) and no stripping.
pybind11_add_module(_granlc NO_EXTRAS ${GRANLC_PYTHON_SOURCES})
target_link_libraries(_granlc PRIVATE granlc_commands granlc_warnings)
set(GRANLC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/granlc)
set_target_properties(_granlc PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRANLC_PYTHON_PACKAGE_DIR})

file(GLOB GRANLC_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/granlc/*.py)
foreach(file ${GRANLC_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${GRANLC_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

# site-packages relative to the install prefix (lib/python3.X/site-packages).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '.', 'platbase': '.'}))"
  OUTPUT_VARIABLE GRANLC_DEFAULT_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REGEX REPLACE "^\\./" "" GRANLC_DEFAULT_SITE "${GRANLC_DEFAULT_SITE}")
set(GRANLC_PYTHON_INSTALL_DIR "${GRANLC_DEFAULT_SITE}" CACHE STRING
    "where `cmake --install` puts the granlc Python package, relative to the install prefix")
install(TARGETS _granlc LIBRARY DESTINATION ${GRANLC_PYTHON_INSTALL_DIR}/granlc)
install(FILES ${GRANLC_PYTHON_FILES} DESTINATION ${GRANLC_PYTHON_INSTALL_DIR}/granlc)
