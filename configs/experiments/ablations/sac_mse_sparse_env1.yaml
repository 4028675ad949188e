# Reward ablation of sac_mse_env1.yaml (results/ablations.md): the paper's sparse reward, +100
# arrival / -10 collision / 0 otherwise, without the training-only progress term.
base: sac_mse_env1.yaml
task: {progress_reward: 0.0}
