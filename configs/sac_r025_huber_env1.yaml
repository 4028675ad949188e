# sac_r025_env1.yaml with a Huber critic loss (delta 1, as the DDPG's), everything else equal:
# the env-1 SAC of results/ (`scripts/reproduce_table2.sh`; see sac_r025_huber_env2.yaml).
scenario: env1
method: sac
agent:
  actor_hidden: [256, 256]
  critic_hidden: [256, 256, 256]
  actor_lr: 3.0e-4
  critic_lr: 3.0e-4
  alpha_lr: 3.0e-4
  tau: 0.01
  critic_loss: huber
task:
  train_arrival_radius: 0.25
  progress_reward: 10.0
train:
  episodes: 1000
