# Lever (results/navigator/): the env-2 DDPG navigator with a collision reward of -100 (the
# paper's -10). The env-2 navigators' misses are range collisions at the corners and beside the
# risers, and at -10 a collision costs what 1 m of progress earns (task.progress_reward 10).
base: ../ddpg_env2.yaml
task:
  reward_collide: -100.0
