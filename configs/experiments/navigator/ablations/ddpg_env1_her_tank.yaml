# Ablation (results/navigator/): the env-1 DDPG navigator with goal relabelling, future, k = 4.
base: ../ddpg_env1.yaml
agent:
  her: {strategy: future, k: 4}
