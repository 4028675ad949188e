# Ablation (results/navigator/): the fixed start with targets over the whole tank (the fixed
# sampler widened to x, y in [-4, 4]): the training's later legs start all over the tank.
base: ../ddpg_env1.yaml
task:
  start_sampling: fixed
  goal_x: [-4.0, 4.0]
  goal_y: [-4.0, 4.0]
