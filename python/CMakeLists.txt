# The pybind11 module `clfnav` (python/clfnav_module.cpp) and its pytest tests.
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(clfnav_python clfnav_module.cpp)
set_target_properties(clfnav_python PROPERTIES OUTPUT_NAME clfnav
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(clfnav_python PRIVATE clfnav::clfnav)
clfnav_set_warnings(clfnav_python)

if(CLFNAV_BUILD_TESTS)
  add_test(NAME python_pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CLFNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR};CLFNAV_EXAMPLE_OUT=${CMAKE_BINARY_DIR}/python/example")
endif()
