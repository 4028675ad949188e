# Paper-preset ablation, the other way (results/paper_preset/): env-1 DDPG of the results
# preset with one paper value, the training arrival radius of 0.25 m.
base: ../table2/ddpg_env1.yaml
task: {train_arrival_radius: 0.25}
