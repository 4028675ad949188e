# Collision-range ablation of the env-2 SAC of results/ (results/ablations.md): the paper's text
# c_o = 0.5 m instead of the code's 0.6 m, in training and test.
base: ../table2/sac_env2.yaml
task: {collision_range: 0.5}
