# Table II, the results preset, at 8 training seeds a row (results/seed_sweep/). Seeds 0-3 of
# some rows were trained before this spec by the retired scripts/seed_sweep.sh; their evaluations are in
# results/table2_seeds.csv and results/seed_sweep/new_seeds.csv. Kept checkpoints every 100
# episodes give the along-training view (scripts/analysis/checkpoint_spread.py).
# Run it: scripts/workflow.sh configs/sweeps/table2_seeds.yaml OUT [--seeds 4-7] (docs/cluster.md).
seeds: "0-7"
tests: [air_water, water_air]
trials: 100
eval_seed: 1000
keep_checkpoints_every: 100
run_name: "{name}_s{seed}"
eval_name: "env{env}_{test}_{method}_s{seed}"
figures: table2
# On a local run the trainings share 2 cores (docs/cluster.md "Filling the free cores").
resources: {fill_cores: 2}
# cost: a training's expected minutes on one core (seed 5 of the results preset, docs/cluster.md):
# the workflow starts the longest first.
experiments:
  - {name: ddpg_env1, experiment: table2/ddpg_env1.yaml, method: ddpg, env: 1, runtime: 240, cost: 17}
  - {name: sac_env1, experiment: table2/sac_env1.yaml, method: sac, env: 1, runtime: 240, cost: 50}
  - {name: ddpg_env2, experiment: table2/ddpg_env2.yaml, method: ddpg, env: 2, runtime: 480, cost: 24}
  - {name: sac_env2, experiment: table2/sac_env2.yaml, method: sac, env: 2, runtime: 480, cost: 64}
baselines:
  - {experiment: table2/lee_env1_air_water.yaml, eval_name: env1_air_water_lee}
  - {experiment: table2/lee_env1_water_air.yaml, eval_name: env1_water_air_lee}
  - {experiment: table2/lee_env2_air_water.yaml, eval_name: env2_air_water_lee}
  - {experiment: table2/lee_env2_water_air.yaml, eval_name: env2_water_air_lee}
