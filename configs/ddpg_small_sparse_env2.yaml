# Reward ablation of ddpg_small_env2.yaml: the same DDPG trained with the paper's sparse
# reward, +100 arrival / -10 collision / 0 otherwise (SPEC §5), that is without the
# training-only progress term of 10 per metre that every results/ agent is trained with.
# Only task.progress_reward differs.
scenario: env2
method: ddpg
agent:
  actor_hidden: [256, 256]
  critic_hidden: [256, 256]
  actor_lr: 3.0e-4
  critic_lr: 3.0e-4
  tau: 0.005
  noise_sigma: 0.3
  noise_decay: 0.995
  noise_sigma_min: 0.1
task:
  train_arrival_radius: 0.5
  progress_reward: 0.0
train:
  episodes: 2500
