# Arrival-radius ablation of the env-2 DDPG of results/: trained at the test's 0.25 m instead of
# the code's 0.5 m. Measured (seed 0, 2500 episodes): 0 % air->water (80 time-outs, 20
# collisions) and 0 % water->air, against 8 % and 98 % at 0.5 m, so results/ keeps 0.5 m.
base: ../table2/ddpg_env2.yaml
task: {train_arrival_radius: 0.25}
