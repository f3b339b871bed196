# `import gripsim` (issue 17): the pybind11 module at build/python/gripsim*.so, and its pytest
# suite in ctest (it compares the module with build/gripsim, so it depends on it).
pybind11_add_module(gripsim_python gripsim_module.cpp)
set_target_properties(gripsim_python PROPERTIES OUTPUT_NAME gripsim
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_compile_definitions(gripsim_python PRIVATE GRIPSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(gripsim_python PRIVATE gripsim_campaign gripsim_render gripsim_physics gripsim_io gripsim_core)
add_dependencies(gripsim_python gripsim)

if(GRIPSIM_BUILD_TESTS)
  add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRIPSIM_EXE=$<TARGET_FILE:gripsim>")
endif()
