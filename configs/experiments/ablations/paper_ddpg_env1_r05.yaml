# Paper-preset ablation (results/paper_preset/): env-1 DDPG of the paper's preset with one
# results value, the training arrival radius of 0.5 m (the authors' code; the test stays 0.25 m).
base: ../table2/paper/ddpg_env1.yaml
task: {train_arrival_radius: 0.5}
