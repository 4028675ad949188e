find_package(GTest REQUIRED)
include(GoogleTest)
# Each tests/test_<module>_<name>.cpp is one test binary linked against huauv_<module> only
# (sim, control, env, rl, io, config), so a module's tests build without the rest; any other
# test_*.cpp links the whole stack and may run the huauv binary.
set(modules common config sim control env rl io)
# The bits that the golden hashes, the checkpoint fixtures and the plain-loop references pin are
# those of the default build: GCC, Release (-O3), -march=native, no sanitizers. In other builds
# (the sanitizer suite, clang) those comparisons are skipped, and say so; the rest still runs.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_BUILD_TYPE STREQUAL "Release" AND HUAUV_NATIVE AND NOT HUAUV_SANITIZE)
  set(HUAUV_REFERENCE_BUILD 1)
else()
  set(HUAUV_REFERENCE_BUILD 0)
endif()
file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${test_srcs})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX MATCH "^test_([a-z]+)" _ ${name})
  set(mod ${CMAKE_MATCH_1})
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HUAUV_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HUAUV_REFERENCE_BUILD=${HUAUV_REFERENCE_BUILD})
  if(mod IN_LIST modules)
    target_link_libraries(${name} PRIVATE huauv_${mod} GTest::gtest GTest::gtest_main)
  else()
    target_link_libraries(${name} PRIVATE huauv_experiment GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE HUAUV_BINARY="$<TARGET_FILE:huauv>")
    add_dependencies(${name} huauv)
  endif()
  math(EXPR case_timeout "300 * ${HUAUV_TEST_TIMEOUT_SCALE}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${case_timeout})
endforeach()
# The fuzz harnesses' seed corpora and past finds (fuzz/harness.hpp).
target_link_libraries(test_fuzz_regressions PRIVATE huauv_fuzz_harness)

# The --quick path of the Table II pipeline (training, 12 evals, report, figures, resume).
add_test(NAME reproduce_table2_quick
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_quick.sh ${CMAKE_BINARY_DIR}/reproduce_quick)
set_tests_properties(reproduce_table2_quick PROPERTIES TIMEOUT 600 LABELS workflow COST 400
                     ENVIRONMENT "HUAUV_BIN=$<TARGET_FILE:huauv>")

# The Snakemake workflow killed (SIGKILL to its process group) at a random moment inside
# training and rerun: resumed from the checkpoints, bit-identical to an uninterrupted run.
# HUAUV_KILL_SEED=N in the environment reproduces a draw.
add_test(NAME workflow_kill_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/workflow/kill_resume.sh ${CMAKE_BINARY_DIR}/workflow_kill_resume)
set_tests_properties(workflow_kill_resume PROPERTIES TIMEOUT 300 LABELS workflow COST 300
                     ENVIRONMENT "HUAUV_BIN=$<TARGET_FILE:huauv>")

# Sweep specs: expansion (names, overrides, manifest) and errors (exit 2 naming file and key).
add_test(NAME workflow_sweep_spec
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/workflow/spec.sh ${CMAKE_BINARY_DIR}/workflow_sweep_spec)
set_tests_properties(workflow_sweep_spec PROPERTIES TIMEOUT 240 LABELS workflow
                     ENVIRONMENT "HUAUV_BIN=$<TARGET_FILE:huauv>")

# The trainings start longest first, by the spec's cost (workflow/scripts/longest_first.py).
add_test(NAME workflow_longest_first
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/workflow/order.sh ${CMAKE_BINARY_DIR}/workflow_longest_first)
set_tests_properties(workflow_longest_first PROPERTIES TIMEOUT 120 LABELS workflow
                     ENVIRONMENT "HUAUV_BIN=$<TARGET_FILE:huauv>")

# workflow/scripts/adopt_runs.py: finished run directories with the sweep's config and seed are
# adopted (not retrained), others skipped, the sources left untouched; kept checkpoints evaluated.
add_test(NAME workflow_adopt
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/workflow/adopt.sh ${CMAKE_BINARY_DIR}/workflow_adopt)
set_tests_properties(workflow_adopt PROPERTIES TIMEOUT 300 LABELS workflow
                     ENVIRONMENT "HUAUV_BIN=$<TARGET_FILE:huauv>")

# scripts/analysis/eval_kept_checkpoints.py against direct evaluations of the kept checkpoints.
add_test(NAME eval_kept_checkpoints_quick
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eval_kept_quick.sh ${CMAKE_BINARY_DIR}/eval_kept_quick)
set_tests_properties(eval_kept_checkpoints_quick PROPERTIES TIMEOUT 300
                     ENVIRONMENT "HUAUV_BIN=$<TARGET_FILE:huauv>")

# scripts/analysis/training_segments.py against segment counts worked out by hand.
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
set_tests_properties(golden_bit_identity PROPERTIES TIMEOUT 300 COST 400)
if(NOT HUAUV_REFERENCE_BUILD)
  set_tests_properties(golden_bit_identity PROPERTIES DISABLED TRUE)  # its hashes are the default build's
endif()

# huauv's HDF5 files damaged at seeded random bytes (metadata, attribute values, chunks) and cut
# short: every reader (report, view, h5py, the scripts' readers and reuse checks) gives the
# undamaged result or refuses the file by name, never a signal or other numbers.
add_test(NAME h5_corruption
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/h5_corruption_check.py $<TARGET_FILE:huauv> ${CMAKE_BINARY_DIR}/h5_corruption)
set_tests_properties(h5_corruption PROPERTIES TIMEOUT 600 COST 200)

# scripts/fuzz.sh refuses bad arguments and settings (exit 2) before it builds anything.
add_test(NAME fuzz_sh_args COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_sh_args.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(fuzz_sh_args PROPERTIES TIMEOUT 60)

# lib/common/fewseed_stats against scipy.stats: a helper prints the C++ answers as JSON and
# tests/fewseed_stats_check.py compares them; scripts/publish/plot_seeds.py on a small generated CSV.
add_executable(fewseed_stats_dump fewseed_stats_dump.cpp)
target_link_libraries(fewseed_stats_dump PRIVATE huauv_common)
add_test(NAME fewseed_stats_scipy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fewseed_stats_check.py $<TARGET_FILE:fewseed_stats_dump>)
set_tests_properties(fewseed_stats_scipy PROPERTIES TIMEOUT 120)
add_test(NAME plot_seeds_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_seeds_check.py ${CMAKE_BINARY_DIR}/plot_seeds_check)
set_tests_properties(plot_seeds_check PROPERTIES TIMEOUT 120)
# scripts/publish/plot_success_map.py on two small env-2 Lee grids (`huauv eval --grid`).
add_test(NAME plot_success_map_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_success_map_check.py $<TARGET_FILE:huauv> ${CMAKE_BINARY_DIR}/plot_success_map_check)

# scripts/analysis/agent_maps.py (agent success maps over seeds, beside Lee) on hand-written grid files, of
# run dirs (seed_sweep.sh and workflow layouts) and a tiny trained policy file, and
# scripts/analysis/checkpoint_spread.py's spreads and final-checkpoint ranks over a committed-style CSV and a run dir, against numbers
# worked by hand; a policy's grid against its checkpoint's (huauv eval); refusals (exit 2).
# scripts/analysis/map_breakdown.py on env-2 maps it flies (Lee, two shipped navigators): its
# straight and detour counts add up to each file's solved pairs, its causes to the failed
# trials; bad inputs exit 2.
add_test(NAME map_breakdown_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/map_breakdown_check.py ${CMAKE_BINARY_DIR}/map_breakdown_check $<TARGET_FILE:huauv>)
set_tests_properties(map_breakdown_check PROPERTIES TIMEOUT 60)

add_test(NAME agent_maps_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/agent_maps_check.py ${CMAKE_BINARY_DIR}/agent_maps_check $<TARGET_FILE:huauv>)
set_tests_properties(agent_maps_check PROPERTIES TIMEOUT 180)

# scripts/analysis/mirror_augmented_table.py (results/mirror_augmented/) on hand-made per-seed CSVs: the two
# sides pooled into one 200-trial evaluation (successes, and the times against numpy), the side
# gap worked by hand, the rows in huauv report's table; a seed given twice or an unknown test exit 2.
add_test(NAME mirror_augmented_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mirror_augmented_check.py ${CMAKE_BINARY_DIR}/mirror_augmented_check $<TARGET_FILE:huauv>)
set_tests_properties(mirror_augmented_check PROPERTIES TIMEOUT 60)

# scripts/publish/table2_from_models.py on the shipped ddpg_env1_s2.policy (--no-lee): its eval files and
# table2_seeds.csv rows equal its manifest rows, a rerun evaluates nothing, an unfinished file is
# evaluated again, a manifest row it does not reproduce exits 1, bad input exits 2. About 7 s.
add_test(NAME table2_from_models
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/table2_from_models_check.py ${CMAKE_BINARY_DIR}/table2_from_models $<TARGET_FILE:huauv>)
set_tests_properties(table2_from_models PROPERTIES TIMEOUT 60)

# The shipped navigators (models/navigator/, results/navigator/): every manifest row reproduced by
# `huauv eval --policy` (scripts/publish/table2_from_models.py checks each against its row). About 5 s.
add_test(NAME navigator_models
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/publish/table2_from_models.py ${CMAKE_BINARY_DIR}/navigator_models
                 --models ${CMAKE_SOURCE_DIR}/models/navigator --no-lee --bin $<TARGET_FILE:huauv>)
set_tests_properties(navigator_models PROPERTIES TIMEOUT 120)

# scripts/publish/ship_models.py refuses a run that did not train its config's episodes (exit 2, nothing
# written) unless --allow-unfinished, and ships finished runs. About 4 s.
add_test(NAME ship_models_unfinished
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ship_models_check.py ${CMAKE_BINARY_DIR}/ship_models_check $<TARGET_FILE:huauv>)
set_tests_properties(ship_models_unfinished PROPERTIES TIMEOUT 120)

# scripts/analysis/selection_oracle.py: the picked checkpoint's map against an independent grid
# evaluation of selected.bin, the best-on-map column, resuming, a run without selection. About 30 s.
add_test(NAME selection_oracle
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/selection_oracle_check.py ${CMAKE_BINARY_DIR}/selection_oracle_check $<TARGET_FILE:huauv>)
set_tests_properties(selection_oracle PROPERTIES TIMEOUT 180)

# The docs test (tests/docs/run_docs.py; docs/usage.md, "The docs test"): every fenced sh, bash and
# python block of README.md, docs/*.md, models/README.md and results/**/README.md runs as written
# in a clean copy, with this build installed on the PATH and HUAUV_DOCS_EPISODES=3, unless marked
# <!-- docs-test: skip (reason) -->. About 2 minutes.
if(HUAUV_PYTHON)
  add_test(NAME docs_examples
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_docs.py ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                   ${CMAKE_BINARY_DIR}/docs_examples)
  set_tests_properties(docs_examples PROPERTIES TIMEOUT 600 COST 500 LABELS docs
                       ENVIRONMENT "${HUAUV_PYTHON_SANITIZER_ENV}")
endif()

# `huauv report` on per-seed CSV fixtures: its statistics against values worked by hand and
# against scipy.stats, the verdicts, refusals (exit 2) and the per-seed figures.
add_test(NAME report_scipy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_check.py $<TARGET_FILE:huauv> ${CMAKE_BINARY_DIR}/report_check)
set_tests_properties(report_scipy PROPERTIES TIMEOUT 120)

# profiles/slurm on a private one-node SLURM (scripts/cluster/slurm_local.sh): resources, the time-limit
# signal, retries and resume, and a clean shutdown by PID. Needs root and `install_deps.sh --slurm`;
# skipped (77) when not root. About 4 min: the long job under its 1-minute SLURM limit, and the
# --quick Table II workflow through profiles/slurm against a local run (alongside).
add_test(NAME slurm_profile_local_cluster
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm.sh ${CMAKE_BINARY_DIR}/slurm_test)
# COST: the longest tests start first, so that ctest -j2 overlaps them with the short ones.
set_tests_properties(slurm_profile_local_cluster PROPERTIES TIMEOUT 600 LABELS slurm COST 1000
                     SKIP_RETURN_CODE 77 ENVIRONMENT "HUAUV_BIN=$<TARGET_FILE:huauv>"
                     RESOURCE_LOCK private_slurm)
# The same private SLURM on a machine whose host name does not resolve (renamed in a UTS
# namespace of the test's own): up, one batch job on the node, down by PID. About 10 s.
add_test(NAME slurm_unresolvable_host
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm_noresolve.sh ${CMAKE_BINARY_DIR}/slurm_noresolve)
set_tests_properties(slurm_unresolvable_host PROPERTIES TIMEOUT 120 LABELS slurm SKIP_RETURN_CODE 77
                     RESOURCE_LOCK private_slurm)
# The profile's job script alone (no SLURM): a SIGTERM that comes before the job's command has
# started still reaches the command, which checkpoints. About 2 s.
add_test(NAME slurm_jobscript_late_command
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_jobscript.sh ${CMAKE_BINARY_DIR}/slurm_jobscript)
set_tests_properties(slurm_jobscript_late_command PROPERTIES TIMEOUT 60 LABELS slurm)

# huauv view (docs/viewer.md): the page's decoding and geometry under node's test runner, and the
# pages of real eval, grid and training files in headless Chromium against the files' datasets,
# with the refusals of bad input (exit 2, no page); view_browser_big the size and open time of 100
# trials x 500 steps, and decimation. 58 s and 41 s side by side (ctest -j2) while two trainings
# held both cores. view_browser also draws the README's screenshot (--screenshot docs/viewer.png).
if(HUAUV_NODE)
  # files named: node 18 searches a directory given to --test, node 22 takes globs instead
  add_test(NAME view_js_unit COMMAND ${HUAUV_NODE} --test test/decode.test.mjs test/geometry.test.mjs
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/viewer)
  set_tests_properties(view_js_unit PROPERTIES TIMEOUT 60)
  add_test(NAME view_browser
           COMMAND ${HUAUV_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/view_check.mjs $<TARGET_FILE:huauv> ${CMAKE_BINARY_DIR}/view_browser)
  add_test(NAME view_browser_big
           COMMAND ${HUAUV_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/view_check.mjs $<TARGET_FILE:huauv> ${CMAKE_BINARY_DIR}/view_browser_big --big)
  set_tests_properties(view_browser view_browser_big PROPERTIES TIMEOUT 240 COST 100)
else()
  message(WARNING "no node: the huauv view tests are not registered (scripts/install_deps.sh installs it)")
endif()

# The Python module's tests (pytest, tests/python/).
if(HUAUV_PYTHON)
  add_subdirectory(python)
endif()
huauv_scale_test_timeouts()
