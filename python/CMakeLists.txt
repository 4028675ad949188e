# The huauv Python package, assembled in build/python/huauv/: the pybind11 extension
# huauv._core plus the pure-Python files of python/huauv/. Use it with PYTHONPATH=build/python.
set(HUAUV_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/huauv)

pybind11_add_module(huauv_python_core MODULE src/module.cpp src/config_adapter.cpp src/vec_env.cpp src/rl.cpp)
set_target_properties(huauv_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${HUAUV_PYTHON_DIR})
target_link_libraries(huauv_python_core PRIVATE huauv_experiment Threads::Threads)

file(GLOB py_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/huauv/*.py)
set(py_outs)
foreach(src ${py_srcs})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${HUAUV_PYTHON_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${HUAUV_PYTHON_DIR}/${name}
                     DEPENDS ${src})
  list(APPEND py_outs ${HUAUV_PYTHON_DIR}/${name})
endforeach()
add_custom_target(huauv_python ALL DEPENDS ${py_outs} huauv_python_core)
