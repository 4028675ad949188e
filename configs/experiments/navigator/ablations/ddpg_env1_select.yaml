# Ablation (results/navigator/): checkpoint choice alone: the results preset's training (the
# Table II DDPG, bit for bit), with a kept checkpoint every 50 episodes for huauv select.
base: ../../table2/ddpg_env1.yaml
train:
  keep_checkpoints_every: 50
