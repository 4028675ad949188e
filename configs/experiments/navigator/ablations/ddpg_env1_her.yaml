# Ablation (results/navigator/): relabelling alone, future, k = 4, on the results preset's
# training (fixed start, targets in x >= 0), with the navigator's buffer and kept checkpoints.
base: ../../table2/ddpg_env1.yaml
agent:
  her: {strategy: future, k: 4}
  buffer_size: 250000
train:
  keep_checkpoints_every: 50
