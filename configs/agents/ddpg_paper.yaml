# 3DNDRL-D (DDPG), the paper's preset (docs/model.md §6): actor 26-3x512-3 tanh, critic
# 29-3x512-1, Adam lr 1e-3, gamma 0.99, tau 0.001, batch 256, buffer 50 000, Huber critic loss.
method: ddpg
agent:
  actor_hidden: [512, 512, 512]
  critic_hidden: [512, 512, 512]
  actor_lr: 1.0e-3
  critic_lr: 1.0e-3
  tau: 0.001
