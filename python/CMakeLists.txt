# The Python module `roughgas` (docs/user/python.md): the libraries the CLI links, through pybind11,
# built into build/python/ (PYTHONPATH=build/python) and installed by `cmake --install` into
# ROUGHGAS_PYTHON_INSTALL_DIR under the prefix.
# NO_EXTRAS: without pybind11's link-time optimization, which only the module's own files would
# get, at the cost of a serial LTO link.
pybind11_add_module(roughgas_python MODULE NO_EXTRAS module.cpp scenario.cpp results.cpp measured.cpp convert.cpp)
target_link_libraries(roughgas_python PRIVATE roughgas_fit)
set_target_properties(roughgas_python PROPERTIES OUTPUT_NAME roughgas LIBRARY_OUTPUT_DIRECTORY
                                                                      ${PROJECT_BINARY_DIR}/python)
# Debian's Python looks in lib/python3.X/dist-packages under /usr/local and /usr.
set(ROUGHGAS_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE STRING "Where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS roughgas_python LIBRARY DESTINATION ${ROUGHGAS_PYTHON_INSTALL_DIR})
