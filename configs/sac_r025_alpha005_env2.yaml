# Temperature ablation of sac_r025_env2.yaml: the same SAC with a fixed temperature
# alpha = 0.05 (agent.alpha_lr 0) instead of the automatic one. In the automatic run the env-2
# alpha rose from about 0.06 to 0.2-0.28 after episode 1250 while training arrivals fell from
# 0.39 to 0.07 per episode; the env-1 alpha stayed at 0.04-0.05. Only the temperature differs.
scenario: env2
method: sac
agent:
  actor_hidden: [256, 256]
  critic_hidden: [256, 256, 256]
  actor_lr: 3.0e-4
  critic_lr: 3.0e-4
  alpha_lr: 0.0
  init_alpha: 0.05
  tau: 0.01
task:
  train_arrival_radius: 0.25
  progress_reward: 10.0
train:
  episodes: 2500
