# Lever (results/navigator/): the env-2 DDPG navigator with the vehicle's own state in its
# observation: z (medium, height above the floor) and the velocity in the yaw frame
# (task.observe_depth, task.observe_velocity; docs/navigator.md). The paper's 26 floats hold
# neither: the agent cannot tell air from water, nor its momentum, and the map's failed pairs
# are range collisions on detours round the risers, weakest water -> air.
base: ../ddpg_env2.yaml
task:
  observe_depth: true
  observe_velocity: true
