# The pybind11 module `clfnav` (python/clfnav_module.cpp) and its pytest tests.
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(clfnav_python clfnav_module.cpp)
set_target_properties(clfnav_python PROPERTIES OUTPUT_NAME clfnav
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(clfnav_python PRIVATE clfnav::clfnav)
clfnav_set_warnings(clfnav_python)
# Where Debian's python3 finds modules (the Debian package installs it there).
set(CLFNAV_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Install folder of the Python module, relative to the prefix")
install(TARGETS clfnav_python LIBRARY DESTINATION ${CLFNAV_PYTHON_INSTALL_DIR})
# The interpreter the module is for (the Debian package depends on it).
set(CLFNAV_PYTHON_VERSION "${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}" CACHE INTERNAL "")

if(CLFNAV_BUILD_TESTS)
  add_test(NAME python_pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CLFNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR};CLFNAV_EXAMPLE_OUT=${CMAKE_BINARY_DIR}/python/example")
endif()
