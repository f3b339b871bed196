# `import gripsim`: the pybind11 module at build/python/gripsim*.so, and its pytest
# suite in ctest (it compares the module with build/gripsim, so it depends on it).
# The package build/python/gripsim/: __init__.py (which refuses, at import, an interpreter the
# module was not built for, naming the one to use) and the compiled _gripsim*.so.
pybind11_add_module(gripsim_python gripsim_module.cpp gripsim_bindings.cpp)
set(GRIPSIM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/gripsim CACHE PATH "where the gripsim package is built")
set_target_properties(gripsim_python PROPERTIES OUTPUT_NAME _gripsim
  LIBRARY_OUTPUT_DIRECTORY ${GRIPSIM_PYTHON_DIR})
set(GRIPSIM_PYTHON_EXECUTABLE ${Python_EXECUTABLE})
set(GRIPSIM_PYTHON_VERSION ${Python_VERSION})
configure_file(gripsim/__init__.py.in ${GRIPSIM_PYTHON_DIR}/__init__.py @ONLY)
file(GLOB gripsim_stale_module ${PROJECT_BINARY_DIR}/python/gripsim.*.so)  # the module before the package
if(gripsim_stale_module)
  file(REMOVE ${gripsim_stale_module})
endif()
target_compile_definitions(gripsim_python PRIVATE GRIPSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(gripsim_python PRIVATE gripsim_campaign gripsim_render gripsim_physics gripsim_io gripsim_core)
add_dependencies(gripsim_python gripsim)

if(GRIPSIM_BUILD_TESTS)
  add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRIPSIM_EXE=$<TARGET_FILE:gripsim>")
endif()
