# 3DNDRL-S (SAC) on env 2: the authors' code preset (sac_code_env2.yaml: actor 2x256, twin
# critics 3x256 with targets, Adam lr 3e-4, gamma 0.99, tau 0.01, automatic temperature with
# target entropy -3, MSE critic loss, batch 256, buffer 50 000), trained with the test's
# arrival radius of 0.25 m (SPEC §5) instead of the code's 0.5 m, as in sac_r025_env1.yaml
# (at 0.5 m the env-1 SAC mean policy circled the target 0.5-0.6 m away). The progress term
# of 10 per metre stays (training only).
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
  progress_reward: 10.0
train:
  episodes: 2500
