# 3DNDRL-S (SAC), the authors' code preset (docs/model.md §6): actor 2x256, twin critics 3x256
# with targets, Adam lr 3e-4, gamma 0.99, tau 0.01, automatic temperature (target entropy -3),
# MSE critic loss, batch 256, buffer 50 000, and the training reward of shaping.yaml.
base: shaping.yaml
method: sac
agent:
  actor_hidden: [256, 256]
  critic_hidden: [256, 256, 256]
  actor_lr: 3.0e-4
  critic_lr: 3.0e-4
  alpha_lr: 3.0e-4
  tau: 0.01
