# One static library per pipeline stage; dependencies point one way:
# config <- sim <- control <- env <- rl <- experiment <- apps  (io is used by experiment only;
# common, the RNG and the few-seed statistics of docs/statistics.md, sits below them all).
function(huauv_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*/*.cpp)
  if(srcs)
    add_library(huauv_${name} STATIC ${srcs})
    target_include_directories(huauv_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(huauv_${name} PUBLIC ${M_DEPS})
  else()
    add_library(huauv_${name} INTERFACE)
    target_include_directories(huauv_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(huauv_${name} INTERFACE ${M_DEPS})
  endif()
endfunction()

huauv_module(common DEPS Eigen3::Eigen)
huauv_module(config DEPS huauv_common yaml-cpp)
# The built-in scenarios env1 and env2 are configs/scenarios/*.yaml, compiled in.
file(READ ${CMAKE_SOURCE_DIR}/configs/scenarios/env1.yaml HUAUV_SCENARIO_ENV1)
file(READ ${CMAKE_SOURCE_DIR}/configs/scenarios/env2.yaml HUAUV_SCENARIO_ENV2)
configure_file(config/builtin_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp @ONLY)
target_sources(huauv_config PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_SOURCE_DIR}/configs/scenarios/env1.yaml ${CMAKE_SOURCE_DIR}/configs/scenarios/env2.yaml)
huauv_module(sim DEPS huauv_config PkgConfig::ODE Eigen3::Eigen)
huauv_module(control DEPS huauv_sim)
huauv_module(env DEPS huauv_control)
huauv_module(rl DEPS huauv_config Eigen3::Eigen Threads::Threads)
huauv_module(io DEPS huauv_config hdf5::hdf5_cpp hdf5::hdf5)
huauv_module(experiment DEPS huauv_env huauv_rl huauv_io spdlog::spdlog Threads::Threads)
target_compile_definitions(huauv_experiment PRIVATE HUAUV_VERSION="${PROJECT_VERSION}")
target_include_directories(huauv_experiment PRIVATE ${HUAUV_GENERATED_DIR})  # git_commit.hpp
add_dependencies(huauv_experiment huauv_git_commit)
