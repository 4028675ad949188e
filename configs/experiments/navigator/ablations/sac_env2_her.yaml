# Ablation (results/navigator/, env-2 SAC): relabelling alone, future, k = 4, on the results
# preset's training (fixed start, targets in x >= 0), with the navigator's buffer and kept
# checkpoints (as ddpg_env1_her.yaml for DDPG).
base: ../../table2/sac_env2.yaml
agent:
  her: {strategy: future, k: 4}
  buffer_size: 250000
train:
  keep_checkpoints_every: 50
