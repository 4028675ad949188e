# Paper-preset ablation (results/paper_preset/): env-1 DDPG of the paper's preset with one
# results value, Polyak tau 0.005.
base: ../table2/paper/ddpg_env1.yaml
agent: {tau: 0.005}
