# Ablation (results/navigator/, env-2 SAC): checkpoint choice alone: the results preset's
# training (the Table II SAC of env 2, bit for bit), with a kept checkpoint every 50 episodes for
# huauv select.
base: ../../table2/sac_env2.yaml
train:
  keep_checkpoints_every: 50
