# Paper-preset ablation (results/paper_preset/): env-1 DDPG of the paper's preset with one
# results value, the training-only progress term of 10 per metre.
base: ../table2/paper/ddpg_env1.yaml
task: {progress_reward: 10.0}
