# Ablation (results/navigator/): the env-2 DDPG navigator with half of its starts and targets
# drawn in the 1 m band along the walls' clearance limit (task.tank_edge_fraction), the arm that
# took every env-1 DDPG seed to the env-1 goal.
base: ../ddpg_env2.yaml
task:
  tank_edge_fraction: 0.5
