# The `neumann` Python module (cmake/python.cmake decides whether it is built) and its pytest
# suite, which ctest runs as python.pytest.
if(NEU_PYTHON_MODULE)
  pybind11_add_module(neumann_python MODULE NO_EXTRAS neumann_module.cpp scene_handle.cpp)
  target_link_libraries(neumann_python PRIVATE neu_integrators neumann_warnings)
  # build/python/neumann.cpython-*.so: `PYTHONPATH=build/python python3 -c 'import neumann'`.
  set_target_properties(neumann_python PROPERTIES OUTPUT_NAME neumann LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
endif()

if(NEU_BUILD_TESTS)
  if(NEU_PYTHON_MODULE)
    add_test(NAME python.pytest
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(python.pytest PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;NEU_CLI=$<TARGET_FILE:neumann>"
      SKIP_RETURN_CODE 77 LABELS python TIMEOUT 600)
  else()
    # Skipped with the reason; a failure where the module must exist (NEU_REQUIRE_PYTHON=1, set by
    # tools/bootstrap.sh test), unless it was left out on purpose (the sanitizer build).
    set(_deliberate 0)
    if(NEU_SANITIZE OR NEUMANN_FUZZ OR NOT NEU_BUILD_PYTHON)
      set(_deliberate 1)
    endif()
    add_test(NAME python.pytest
             COMMAND sh -c "echo 'python.pytest: the neumann Python module was not built: ${NEU_PYTHON_WHY}'; \
if [ ${_deliberate} = 0 ] && [ \"$NEU_REQUIRE_PYTHON\" = 1 ]; then echo 'NEU_REQUIRE_PYTHON=1: failing'; exit 1; fi; exit 77")
    set_tests_properties(python.pytest PROPERTIES SKIP_RETURN_CODE 77 LABELS python)
  endif()
endif()
