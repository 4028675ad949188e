# The navigators of results/navigator/ on env 2 (docs/navigator.md): DDPG, SAC and TD3 with
# tank-wide starts and targets and the checkpoint chosen on validation pairs (no relabelling),
# 4 training seeds, each flown on both Table II tests (100 trials) and the default success map.
# Run it: scripts/workflow.sh configs/sweeps/navigator_env2.yaml OUT (docs/cluster.md).
seeds: 4
tests: [air_water, water_air]
trials: 100
eval_seed: 1000
run_name: "{name}_s{seed}"
eval_name: "env{env}_{test}_{method}_s{seed}"
resources: {fill_cores: 1}
# The checkpoint each run flies: the best on 200 validation pairs a direction (huauv select). On
# env 2 the picks are far from saturated, and 50 pairs picked on noise: 200 lift the map air ->
# water on 3 of 4 DDPG seeds and on every SAC seed (results/navigator/validation200_*_env2/).
select: {pairs: 200, seed: 778}
experiments:
  - {name: nav_ddpg_env2, experiment: navigator/ddpg_env2.yaml, method: ddpg, env: 2, runtime: 480, cost: 30}
  - {name: nav_sac_env2, experiment: navigator/sac_env2.yaml, method: sac, env: 2, runtime: 480, cost: 70}
  - {name: nav_td3_env2, experiment: navigator/td3_env2.yaml, method: td3, env: 2, runtime: 480, cost: 30}
baselines:
  - {experiment: table2/lee_env2_air_water.yaml, eval_name: env2_air_water_lee}
  - {experiment: table2/lee_env2_water_air.yaml, eval_name: env2_water_air_lee}
