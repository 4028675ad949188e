# Python API tests (docs/python.md), run with Debian's python3-pytest against build/python.
add_executable(nav_env_trace nav_env_trace.cpp)
target_link_libraries(nav_env_trace PRIVATE huauv_env huauv_config)

set(py_env
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    "HUAUV_BIN=$<TARGET_FILE:huauv>"
    "HUAUV_TRACE_BIN=$<TARGET_FILE:nav_env_trace>"
    "HUAUV_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
    ${HUAUV_PYTHON_SANITIZER_ENV})
file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t ${py_tests})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME python_${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python_${name} PROPERTIES TIMEOUT 300 ENVIRONMENT "${py_env}")
endforeach()
huauv_scale_test_timeouts()
