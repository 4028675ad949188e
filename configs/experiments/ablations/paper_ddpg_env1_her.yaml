# Paper-preset ablation (results/paper_preset/): env-1 DDPG of the paper's preset with goal
# relabelling added (docs/navigator.md), the standard remedy for its sparse reward.
base: ../table2/paper/ddpg_env1.yaml
agent: {her: {strategy: future, k: 4}}
