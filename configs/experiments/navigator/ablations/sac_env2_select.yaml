# Ablation (results/navigator/, env-2 SAC): checkpoint choice alone: the results preset's
# training (the Table II SAC of env 2's config), with a kept checkpoint every 50 episodes for
# huauv select. It draws from today's random streams (task.rng_streams: 2), so its runs are not
# the committed Table II seeds, which were trained on the old ones (docs/configs.md).
base: ../../table2/sac_env2.yaml
train:
  keep_checkpoints_every: 50
