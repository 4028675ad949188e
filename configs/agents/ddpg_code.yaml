# 3DNDRL-D (DDPG), the authors' code preset (docs/model.md §6): actor and critic 2x512, Adam lr
# 3e-4, gamma 0.99, tau 0.001, batch 256, buffer 50 000, Huber critic loss, arrival transitions
# pushed 3x, one update per env step after 1024 transitions. OU noise theta 0.15, sigma 0.3
# decaying x0.995 per episode to 0.1, and the training reward of shaping.yaml.
base: shaping.yaml
method: ddpg
agent:
  actor_hidden: [512, 512]
  critic_hidden: [512, 512]
  actor_lr: 3.0e-4
  critic_lr: 3.0e-4
  tau: 0.001
  noise_sigma: 0.3
  noise_decay: 0.995
  noise_sigma_min: 0.1
