# 3DNDRL-D (DDPG) on env 2, trained at the test arrival radius: ddpg_small_env2.yaml (a small
# fast-learning variant of the authors' code preset, SPEC §6: actor and critic 2x256, Adam lr
# 3e-4, gamma 0.99, tau 0.005, batch 256, buffer 50 000, Huber critic loss, arrival transitions
# pushed 3x, OU sigma 0.3 x0.995/episode down to 0.1, progress term 10 per metre, training
# only) with train_arrival_radius 0.25 m instead of the code's 0.5 m. At 0.5 m, 34 of 100
# env-2 air->water test trials timed out hovering 0.27-0.57 m from the target.
# Measured (seed 0, 2500 episodes, Table II test): 0 % air->water (80 time-outs, 20
# collisions) and 0 % water->air (riser), against 8 % and 98 % at 0.5 m, so the results
# preset keeps ddpg_small_env2.yaml. Kept as the arrival-radius ablation.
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
  train_arrival_radius: 0.25
  progress_reward: 10.0
train:
  episodes: 2500
