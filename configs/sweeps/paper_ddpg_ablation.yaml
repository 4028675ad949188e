# Which of the paper preset's differences keeps its env-1 DDPG from learning
# (results/paper_preset/ablation.md): one factor at a time, from the paper's preset towards the
# results preset (paper_*) and back (results_*), each flown on both Table II tests (100 trials).
# The two ends are the paper-preset row (table2_paper.yaml) and the headline row (table2.yaml),
# seed 0 both. Seed 0 for every arm; seed 1 for the arms that change the outcome
# (--seeds 1-1 on the same OUT).
# Run it: scripts/workflow.sh configs/sweeps/paper_ddpg_ablation.yaml OUT (docs/cluster.md).
seeds: 1
tests: [air_water, water_air]
trials: 100
eval_seed: 1000
run_name: "{name}_s{seed}"
eval_name: "env{env}_{test}_{name}_s{seed}"
resources: {fill_cores: 1}
# cost: expected minutes on one core, estimated: 3x512 runs about 45 (the paper-preset row took
# 44 min), 2x256 runs about 17 (table2.yaml); a run that learns has longer episodes and costs more.
experiments:
  - {name: paper_progress, experiment: ablations/paper_ddpg_env1_progress.yaml, method: ddpg, env: 1, runtime: 480, cost: 60}
  - {name: paper_r05, experiment: ablations/paper_ddpg_env1_r05.yaml, method: ddpg, env: 1, runtime: 480, cost: 45}
  - {name: paper_tau005, experiment: ablations/paper_ddpg_env1_tau005.yaml, method: ddpg, env: 1, runtime: 480, cost: 45}
  - {name: paper_lr3e4, experiment: ablations/paper_ddpg_env1_lr3e4.yaml, method: ddpg, env: 1, runtime: 480, cost: 45}
  - {name: paper_2x256, experiment: ablations/paper_ddpg_env1_2x256.yaml, method: ddpg, env: 1, runtime: 240, cost: 17}
  - {name: paper_noise, experiment: ablations/paper_ddpg_env1_noise.yaml, method: ddpg, env: 1, runtime: 480, cost: 45}
  - {name: paper_her, experiment: ablations/paper_ddpg_env1_her.yaml, method: ddpg, env: 1, runtime: 480, cost: 45}
  - {name: results_sparse, experiment: ablations/results_ddpg_env1_sparse.yaml, method: ddpg, env: 1, runtime: 240, cost: 17}
  - {name: results_r025, experiment: ablations/results_ddpg_env1_r025.yaml, method: ddpg, env: 1, runtime: 240, cost: 17}
  - {name: results_tau0001, experiment: ablations/results_ddpg_env1_tau0001.yaml, method: ddpg, env: 1, runtime: 240, cost: 17}
  - {name: results_lr1e3, experiment: ablations/results_ddpg_env1_lr1e3.yaml, method: ddpg, env: 1, runtime: 240, cost: 17}
  - {name: results_3x512, experiment: ablations/results_ddpg_env1_3x512.yaml, method: ddpg, env: 1, runtime: 480, cost: 60}
  - {name: results_noise, experiment: ablations/results_ddpg_env1_noise.yaml, method: ddpg, env: 1, runtime: 240, cost: 17}
