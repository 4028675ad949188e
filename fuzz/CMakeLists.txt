# The fuzz harnesses' bodies (fuzz/harness.hpp): linked by tests/test_fuzz_regressions.cpp in
# every build and, with -DHUAUV_FUZZ=ON (clang), by the libFuzzer executables that
# scripts/fuzz.sh runs.
add_library(huauv_fuzz_harness STATIC harness.cpp)
target_include_directories(huauv_fuzz_harness PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(huauv_fuzz_harness PUBLIC huauv_experiment)
if(HUAUV_FUZZ)
  set(harnesses config checkpoint policy h5)
  foreach(h ${harnesses})
    add_executable(fuzz_${h} fuzz_${h}.cpp)
    target_link_libraries(fuzz_${h} PRIVATE huauv_fuzz_harness)
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
    list(APPEND fuzz_targets fuzz_${h})
  endforeach()
  add_custom_target(fuzz_all DEPENDS ${fuzz_targets})
endif()
