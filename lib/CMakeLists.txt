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
# The BF16 GEMM kernel (agent.precision: bf16) is compiled for AVX512_BF16 whatever the target,
# and runs only where the CPU has it (rl/gemm_bf16.hpp); without compiler support it is a stub.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx512f -mavx512bw -mavx512bf16" HUAUV_HAVE_MAVX512BF16)
if(HUAUV_HAVE_MAVX512BF16)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/rl/gemm_bf16.cpp PROPERTIES
                              COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512bf16")
endif()
huauv_module(io DEPS huauv_config hdf5::hdf5_cpp hdf5::hdf5)
huauv_module(experiment DEPS huauv_env huauv_rl huauv_io spdlog::spdlog Threads::Threads)
target_compile_definitions(huauv_experiment PRIVATE HUAUV_VERSION="${PROJECT_VERSION}")
target_include_directories(huauv_experiment PRIVATE ${HUAUV_GENERATED_DIR})  # git_commit.hpp
add_dependencies(huauv_experiment huauv_git_commit)
# `huauv view` (docs/viewer.md): the page's script, viewer/ bundled by esbuild at every build
# (offline: esbuild from viewer/node_modules, which scripts/install_deps.sh fills with npm ci)
# and compiled in. Without node or node_modules the stub says why and `huauv view` prints it.
huauv_module(view DEPS huauv_experiment)
set(HUAUV_VIEWER_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp)
find_program(HUAUV_NODE node)
if(HUAUV_NODE)
  add_custom_target(huauv_viewer_bundle ALL
    COMMAND ${HUAUV_NODE} ${CMAKE_SOURCE_DIR}/viewer/build.mjs --cpp ${HUAUV_VIEWER_BUNDLE}
    BYPRODUCTS ${HUAUV_VIEWER_BUNDLE}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/viewer
    COMMENT "viewer page (viewer/build.mjs)")
  add_dependencies(huauv_view huauv_viewer_bundle)
else()
  file(WRITE ${HUAUV_VIEWER_BUNDLE}.new
       "#include \"view/viewer_bundle.hpp\"\nnamespace huauv::view {\n"
       "std::string_view viewer_bundle() { return {}; }\n"
       "const char* viewer_bundle_missing_reason() { return \"no node at build time\"; }\n}\n")
  file(COPY_FILE ${HUAUV_VIEWER_BUNDLE}.new ${HUAUV_VIEWER_BUNDLE} ONLY_IF_DIFFERENT)
endif()
target_sources(huauv_view PRIVATE ${HUAUV_VIEWER_BUNDLE})
