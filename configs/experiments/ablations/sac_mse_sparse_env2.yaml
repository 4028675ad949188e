# Reward ablation of sac_mse_env2.yaml (results/ablations.md): the paper's sparse reward, without
# the training-only progress term (with it, a flight that gains more than 1 m on the target
# before it collides still nets a positive return); a kept checkpoint every 100 episodes.
base: sac_mse_env2.yaml
task: {progress_reward: 0.0}
train: {keep_checkpoints_every: 100}
