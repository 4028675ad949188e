# Ablation (results/navigator/, env-2 SAC): all together: the env-2 SAC navigator (whole-tank
# starts and targets, checkpoint choice) with goal relabelling, future, k = 4.
base: ../sac_env2.yaml
agent:
  her: {strategy: future, k: 4}
