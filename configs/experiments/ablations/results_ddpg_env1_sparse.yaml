# Paper-preset ablation, the other way (results/paper_preset/): env-1 DDPG of the results
# preset with one paper value, the sparse reward (no progress term).
base: ../table2/ddpg_env1.yaml
task: {progress_reward: 0.0}
