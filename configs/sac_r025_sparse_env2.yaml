# Reward ablation of sac_r025_env2.yaml: the same SAC (authors' code preset, training arrival
# radius 0.25 m) trained with the paper's sparse reward, +100 arrival / -10 collision / 0
# otherwise (SPEC §5), without the training-only progress term of 10 per metre. With that
# term a flight that gains more than 1 m on the target before it collides still nets a
# positive return. Only task.progress_reward differs, plus a kept checkpoint every 100 episodes.
scenario: env2
method: sac
agent:
  actor_hidden: [256, 256]
  critic_hidden: [256, 256, 256]
  actor_lr: 3.0e-4
  critic_lr: 3.0e-4
  alpha_lr: 3.0e-4
  tau: 0.01
task:
  train_arrival_radius: 0.25
  progress_reward: 0.0
train:
  episodes: 2500
  keep_checkpoints_every: 100
