# Levers on the env-2 DDPG navigator (results/navigator/): one change each to
# configs/experiments/navigator/ddpg_env2.yaml, trained and chosen as the navigator is (200
# validation pairs a direction, seed 778), 4 training seeds, each flown on both Table II tests.
# Run it: scripts/workflow.sh configs/sweeps/navigator_env2_levers.yaml OUT (docs/cluster.md).
seeds: 4
tests: [air_water, water_air]
trials: 100
eval_seed: 1000
run_name: "{name}_s{seed}"
eval_name: "env{env}_{test}_{name}_s{seed}"
resources: {fill_cores: 1}
select: {pairs: 200, seed: 778}
experiments:
  - {name: lev_ddpg_env2_collide100, experiment: navigator/ablations/ddpg_env2_collide100.yaml, method: ddpg, env: 2, runtime: 480, cost: 30}
  - {name: lev_ddpg_env2_r025, experiment: navigator/ablations/ddpg_env2_r025.yaml, method: ddpg, env: 2, runtime: 480, cost: 30}
  - {name: lev_ddpg_env2_state, experiment: navigator/ablations/ddpg_env2_state.yaml, method: ddpg, env: 2, runtime: 480, cost: 30}
