# The navigators of results/navigator/ on env 1 (docs/navigator.md): DDPG and SAC with
# tank-wide starts and targets and the checkpoint chosen on validation pairs (no relabelling),
# 4 training seeds, each flown on both Table II tests (100 trials) and the default success map.
# Run it: scripts/workflow.sh configs/sweeps/navigator_env1.yaml OUT (docs/cluster.md).
seeds: 4
tests: [air_water, water_air]
trials: 100
eval_seed: 1000
run_name: "{name}_s{seed}"
eval_name: "env{env}_{test}_{method}_s{seed}"
resources: {fill_cores: 1}
# The checkpoint each run flies: the best on 50 validation pairs a direction (huauv select).
select: {pairs: 50, seed: 777}
experiments:
  - {name: nav_ddpg_env1, experiment: navigator/ddpg_env1.yaml, method: ddpg, env: 1, runtime: 240, cost: 20}
  - {name: nav_sac_env1, experiment: navigator/sac_env1.yaml, method: sac, env: 1, runtime: 240, cost: 55}
baselines:
  - {experiment: table2/lee_env1_air_water.yaml, eval_name: env1_air_water_lee}
  - {experiment: table2/lee_env1_water_air.yaml, eval_name: env1_water_air_lee}
