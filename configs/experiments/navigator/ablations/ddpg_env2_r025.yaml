# Lever (results/navigator/): the env-2 DDPG navigator trained at the test's arrival radius,
# 0.25 m (the paper's; the results preset trains at the authors' code's 0.5 m). At 0.5 m a
# training target is replaced before the vehicle is within the 0.25 m that the maps' and
# Table II's arrivals need, so the last 0.25 m of an approach is never practised; the map's
# failing cells are at the walls, where that approach ends 0.6-0.85 m from a wall.
base: ../ddpg_env2.yaml
task:
  train_arrival_radius: 0.25
