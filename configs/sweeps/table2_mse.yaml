# Table II with the SAC's MSE critic loss (results/sac_mse/; scripts/reproduce_table2.sh --preset mse).
# Run it: scripts/workflow.sh configs/sweeps/table2_mse.yaml OUT (format: docs/cluster.md "Sweep spec").
# The Table II layout: OUT/train/{method}_env{env}_s{seed}/, OUT/eval/env{env}_{test}_{method}_s{seed}.h5
# and the LEE rows OUT/eval/env{env}_{test}_lee.h5, read by huauv report and scripts/publish/plot_figures.py.
seeds: 1
tests: [air_water, water_air]
trials: 100
eval_seed: 1000
run_name: "{name}_s{seed}"
eval_name: "env{env}_{test}_{method}_s{seed}"
figures: table2
# On a local run the trainings share 2 cores (docs/cluster.md "Filling the free cores").
resources: {fill_cores: 2}
# cost: a training's expected minutes on one core (seed 5 of the results preset, docs/cluster.md):
# the workflow starts the longest first.
experiments:
  - {name: ddpg_env1, experiment: table2/ddpg_env1.yaml, method: ddpg, env: 1, runtime: 240, cost: 17}
  - {name: sac_env1, experiment: ablations/sac_mse_env1.yaml, method: sac, env: 1, runtime: 240, cost: 50}
  - {name: ddpg_env2, experiment: table2/ddpg_env2.yaml, method: ddpg, env: 2, runtime: 480, cost: 24}
  - {name: sac_env2, experiment: ablations/sac_mse_env2.yaml, method: sac, env: 2, runtime: 480, cost: 64}
# The LEE rows: evaluated only, with the full Table II configs (also in the quick variant).
baselines:
  - {experiment: table2/lee_env1_air_water.yaml, eval_name: env1_air_water_lee}
  - {experiment: table2/lee_env1_water_air.yaml, eval_name: env1_water_air_lee}
  - {experiment: table2/lee_env2_air_water.yaml, eval_name: env2_air_water_lee}
  - {experiment: table2/lee_env2_water_air.yaml, eval_name: env2_water_air_lee}
