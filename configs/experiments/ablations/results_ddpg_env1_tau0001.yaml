# Paper-preset ablation, the other way (results/paper_preset/): env-1 DDPG of the results
# preset with one paper value, Polyak tau 0.001.
base: ../table2/ddpg_env1.yaml
agent: {tau: 0.001}
