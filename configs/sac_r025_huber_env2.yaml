# sac_r025_env2.yaml with a Huber critic loss (delta 1, as the DDPG's), everything else equal:
# the env-2 SAC of results/ (`scripts/reproduce_table2.sh`). Why: with the MSE loss the env-2
# SAC critics drift in every run (the critic loss of a 250-episode block grows 57-22 000x,
# and mean Q passes 1 000 in two runs) and the agent never learns env 2, while the env-1 SAC
# and the Huber-loss DDPG stay put (results/ablations.md, "Critic loss").
scenario: env2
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
  episodes: 2500
