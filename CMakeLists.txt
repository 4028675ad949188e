cmake_minimum_required(VERSION 3.25)
project(huauv VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 -march baseline: no -ffast-math, so results are bit-reproducible for a given binary.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
option(HUAUV_NATIVE "Tune for this CPU (-march=native)" ON)
if(HUAUV_NATIVE)
  add_compile_options(-march=native)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Sanitizer build of the whole suite (docs/testing.md): -DHUAUV_SANITIZE=address,undefined, in its
# own build folder. Every report aborts (no recovery), so a report fails its test.
set(HUAUV_SANITIZE "" CACHE STRING "Sanitizers (-fsanitize=LIST), e.g. address,undefined; empty: none")
# The libFuzzer harnesses (fuzz/, scripts/fuzz.sh): clang, everything instrumented for coverage,
# under ASan and UBSan unless HUAUV_SANITIZE says otherwise.
option(HUAUV_FUZZ "Build the libFuzzer harnesses fuzz_* (clang only)" OFF)
if(HUAUV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HUAUV_FUZZ needs clang (libFuzzer): configure with CXX=clang++ CC=clang (scripts/fuzz.sh does)")
  endif()
  if(NOT HUAUV_SANITIZE)
    set(HUAUV_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(HUAUV_SANITIZE)
  add_compile_options(-fsanitize=${HUAUV_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HUAUV_SANITIZE})
  # python3 loads the ASan-built module only with GCC's runtime preloaded; its own allocations
  # are no leaks of ours. libstdc++ is preloaded too: python3 does not link it, so ASan's
  # __cxa_throw interceptor found no real one at start-up and the module's first C++ exception
  # ended the process ("CHECK failed: asan_interceptors.cpp:320", exit 1, hidden by pytest).
  # The tests that import the module run with this environment.
  if(HUAUV_SANITIZE MATCHES "address" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6 OUTPUT_VARIABLE cxx_runtime
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(HUAUV_PYTHON_SANITIZER_ENV "LD_PRELOAD=${asan_runtime}:${cxx_runtime}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()

# Sanitized code runs 2-5x slower, so the tests' time limits are scaled in such a build.
if(HUAUV_SANITIZE)
  set(HUAUV_TEST_TIMEOUT_SCALE 4 CACHE STRING "Factor on every test's TIMEOUT")
else()
  set(HUAUV_TEST_TIMEOUT_SCALE 1 CACHE STRING "Factor on every test's TIMEOUT")
endif()
function(huauv_scale_test_timeouts)  # call at the end of a folder that adds tests
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t ${tests})
    get_test_property(${t} TIMEOUT limit)
    if(limit)
      math(EXPR limit "${limit} * ${HUAUV_TEST_TIMEOUT_SCALE}")
      set_tests_properties(${t} PROPERTIES TIMEOUT ${limit})
    endif()
  endforeach()
endfunction()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(Threads REQUIRED)

# Python module (python/, docs/python.md): built against Debian's /usr/bin/python3 (which has
# numpy), not whichever python3 comes first on PATH. Default ON when pybind11 is found.
if(NOT DEFINED Python_EXECUTABLE AND DEFINED Python3_EXECUTABLE)
  set(Python_EXECUTABLE ${Python3_EXECUTABLE})
elseif(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
option(HUAUV_PYTHON "Build the huauv Python module (pybind11)" ${pybind11_FOUND})
if(HUAUV_PYTHON)
  # The stage libraries are linked into the extension module too.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Git commit for `huauv --version` and output provenance, refreshed at every build.
set(HUAUV_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(huauv_git_commit ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${HUAUV_GENERATED_DIR}/git_commit.hpp
          -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${HUAUV_GENERATED_DIR}/git_commit.hpp
  COMMENT "git commit for huauv --version")

add_subdirectory(lib)
add_subdirectory(apps)
add_subdirectory(fuzz)
if(HUAUV_PYTHON)
  add_subdirectory(python)
endif()

include(CTest)
if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()
option(HUAUV_BENCH "Build Google Benchmark benchmarks" ON)
if(HUAUV_BENCH)
  add_subdirectory(bench)
endif()
