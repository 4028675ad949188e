# Ablation (results/navigator/): checkpoint choice alone: the results preset's training (the
# Table II DDPG's config), with a kept checkpoint every 50 episodes for huauv select. It draws
# from today's random streams (task.rng_streams: 2), so its runs are not the committed Table II
# seeds, which were trained on the old ones (docs/configs.md, "Random streams").
base: ../../table2/ddpg_env1.yaml
train:
  keep_checkpoints_every: 50
