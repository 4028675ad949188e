# Ablation (results/navigator/): the env-1 DDPG navigator with half of its starts and targets
# drawn in the 1 m band along the walls' clearance limit (task.tank_edge_fraction), where the
# navigators fail the success map's outer ring and corners.
base: ../ddpg_env1.yaml
task:
  tank_edge_fraction: 0.5
