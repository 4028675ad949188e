# Reward ablation of sac_r025_env1.yaml: the same SAC (authors' code preset, training arrival
# radius 0.25 m) trained with the paper's sparse reward, +100 arrival / -10 collision / 0
# otherwise (SPEC §5), that is without the training-only progress term of 10 per metre that
# every results/ agent is trained with. Only task.progress_reward differs.
scenario: env1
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
  episodes: 1000
