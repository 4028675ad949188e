find_package(GTest REQUIRED)
include(GoogleTest)
# Each tests/test_<module>_<name>.cpp is one test binary linked against huauv_<module> only
# (sim, control, env, rl, io, config), so a module's tests build without the rest; any other
# test_*.cpp links the whole stack and may run the huauv binary.
set(modules common config sim control env rl io)
file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${test_srcs})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX MATCH "^test_([a-z]+)" _ ${name})
  set(mod ${CMAKE_MATCH_1})
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HUAUV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(mod IN_LIST modules)
    target_link_libraries(${name} PRIVATE huauv_${mod} GTest::gtest GTest::gtest_main)
  else()
    target_link_libraries(${name} PRIVATE huauv_experiment GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE HUAUV_BINARY="$<TARGET_FILE:huauv>")
    add_dependencies(${name} huauv)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()

# The --quick path of the Table II pipeline (training, 12 evals, report, figures, resume).
add_test(NAME reproduce_table2_quick
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_quick.sh ${CMAKE_BINARY_DIR}/reproduce_quick)
set_tests_properties(reproduce_table2_quick PROPERTIES TIMEOUT 600
                     ENVIRONMENT "HUAUV_BIN=$<TARGET_FILE:huauv>")

# scripts/eval_kept_checkpoints.py against direct evaluations of the kept checkpoints.
add_test(NAME eval_kept_checkpoints_quick
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eval_kept_quick.sh ${CMAKE_BINARY_DIR}/eval_kept_quick)
set_tests_properties(eval_kept_checkpoints_quick PROPERTIES TIMEOUT 300
                     ENVIRONMENT "HUAUV_BIN=$<TARGET_FILE:huauv>")

# scripts/training_segments.py against segment counts worked out by hand.
add_test(NAME training_segments_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/training_segments_check.py)
set_tests_properties(training_segments_check PROPERTIES TIMEOUT 60)

# The configs/ reorganisation changed no experiment: every old config file resolves as its
# replacement does (tests/config_layout_check.py).
add_test(NAME config_layout_equivalence
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/config_layout_check.py $<TARGET_FILE:huauv>)
set_tests_properties(config_layout_equivalence PROPERTIES TIMEOUT 60)

# Bit-identity regression: dataset hashes of a fixed set of jobs against tests/golden/hashes.json
# (update with `tests/golden/regress.py build/apps/huauv /tmp/g --update` when a change is meant
# to alter results, and say so in the commit).
add_test(NAME golden_bit_identity
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/golden/regress.py $<TARGET_FILE:huauv> ${CMAKE_BINARY_DIR}/golden)
set_tests_properties(golden_bit_identity PROPERTIES TIMEOUT 300)

# lib/common/fewseed_stats against scipy.stats: a helper prints the C++ answers as JSON and
# tests/fewseed_stats_check.py compares them; scripts/plot_seeds.py on a small generated CSV.
add_executable(fewseed_stats_dump fewseed_stats_dump.cpp)
target_link_libraries(fewseed_stats_dump PRIVATE huauv_common)
add_test(NAME fewseed_stats_scipy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fewseed_stats_check.py $<TARGET_FILE:fewseed_stats_dump>)
set_tests_properties(fewseed_stats_scipy PROPERTIES TIMEOUT 120)
add_test(NAME plot_seeds_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_seeds_check.py ${CMAKE_BINARY_DIR}/plot_seeds_check)
set_tests_properties(plot_seeds_check PROPERTIES TIMEOUT 120)
# scripts/plot_success_map.py on two small env-2 Lee grids (`huauv eval --grid`).
add_test(NAME plot_success_map_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_success_map_check.py $<TARGET_FILE:huauv> ${CMAKE_BINARY_DIR}/plot_success_map_check)

# profiles/slurm on a private one-node SLURM (scripts/slurm_local.sh): resources, the time-limit
# signal, retries and resume, and a clean shutdown by PID. Needs root and `install_deps.sh --slurm`;
# skipped (77) when not root. About 2-3 min, mostly the 1-minute SLURM time limit of the long job.
add_test(NAME slurm_profile_local_cluster
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm.sh ${CMAKE_BINARY_DIR}/slurm_test)
set_tests_properties(slurm_profile_local_cluster PROPERTIES TIMEOUT 420 LABELS slurm
                     SKIP_RETURN_CODE 77)

# The Python module's tests (pytest, tests/python/).
if(HUAUV_PYTHON)
  add_subdirectory(python)
endif()
