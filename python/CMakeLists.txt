# The Python module (docs/PYTHON.md): fastshade/_fastshade.so built with pybind11 beside the
# package's Python files in ${CMAKE_CURRENT_BINARY_DIR}/fastshade, so that the tests import
# the build with PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}; installed into the prefix's
# dist-packages, where Debian's python3 looks (/usr/local/lib/python3.X/dist-packages).
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(fastshade_python MODULE NO_EXTRAS src/module.cc)  # NO_EXTRAS: no LTO
target_link_libraries(fastshade_python PRIVATE fastshade fastshade_flags)
add_dependencies(fastshade_python fastshade_importers)
set_target_properties(fastshade_python PROPERTIES OUTPUT_NAME _fastshade
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fastshade)

set(FASTSHADE_PYTHON_FILES fastshade/__init__.py fastshade/__init__.pyi fastshade/py.typed fastshade/batch.py)
foreach(f ${FASTSHADE_PYTHON_FILES})
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPYONLY)
endforeach()

set(FASTSHADE_PYTHON_INSTALL_DIR
  "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where the Python package is installed, relative to the prefix")
# The module finds libfastshade.so relative to itself, under whatever prefix it is installed.
file(RELATIVE_PATH FASTSHADE_PYTHON_TO_LIB "/p/${FASTSHADE_PYTHON_INSTALL_DIR}/fastshade" "/p/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(fastshade_python PROPERTIES INSTALL_RPATH "$ORIGIN/${FASTSHADE_PYTHON_TO_LIB}")
install(TARGETS fastshade_python LIBRARY DESTINATION ${FASTSHADE_PYTHON_INSTALL_DIR}/fastshade)
install(FILES ${FASTSHADE_PYTHON_FILES} DESTINATION ${FASTSHADE_PYTHON_INSTALL_DIR}/fastshade)
