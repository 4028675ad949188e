# Table II, the paper's 3x512 networks (scripts/reproduce_table2.sh --preset paper).
# Run it: scripts/workflow.sh configs/sweeps/table2_paper.yaml OUT (format: docs/cluster.md "Sweep spec").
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
# cost: a training's expected minutes on one core, estimated, not measured: the results preset's
# costs (table2.yaml) times the ratio of the update times `huauv bench` gives for the 3x512
# networks (DDPG 12.0 against 1.66 ms, SAC 18.5 against 3.98 ms). The workflow starts the
# longest first.
experiments:
  - {name: ddpg_env1, experiment: table2/paper/ddpg_env1.yaml, method: ddpg, env: 1, runtime: 1440, cost: 123}
  - {name: sac_env1, experiment: table2/paper/sac_env1.yaml, method: sac, env: 1, runtime: 1440, cost: 232}
  - {name: ddpg_env2, experiment: table2/paper/ddpg_env2.yaml, method: ddpg, env: 2, runtime: 2880, cost: 174}
  - {name: sac_env2, experiment: table2/paper/sac_env2.yaml, method: sac, env: 2, runtime: 2880, cost: 297}
# The LEE rows: evaluated only, with the full Table II configs (also in the quick variant).
baselines:
  - {experiment: table2/lee_env1_air_water.yaml, eval_name: env1_air_water_lee}
  - {experiment: table2/lee_env1_water_air.yaml, eval_name: env1_water_air_lee}
  - {experiment: table2/lee_env2_air_water.yaml, eval_name: env2_air_water_lee}
  - {experiment: table2/lee_env2_water_air.yaml, eval_name: env2_water_air_lee}
