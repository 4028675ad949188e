# 3DNDRL-S (SAC), the paper's preset (docs/model.md §6): 3x512 actor and twin critics, Adam lr
# 1e-3, gamma 0.99, tau 0.01, automatic temperature (target entropy -3), MSE critic loss.
method: sac
agent:
  actor_hidden: [512, 512, 512]
  critic_hidden: [512, 512, 512]
  actor_lr: 1.0e-3
  critic_lr: 1.0e-3
  alpha_lr: 1.0e-3
  tau: 0.01
