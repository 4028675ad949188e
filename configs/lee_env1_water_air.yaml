# Table II, env 1, Water-Air, LEE baseline (SPEC §5). The position reference moves from the start
# to the target in a straight line at 0.25 m/s, the agents' speed limit (task.v_max, vz_max).
# With reference_speed 0, the SPEC §4 step reference, the env-1 air-to-water descent
# saturates the thrust at zero and overshoots the floor bound (README, Lee baseline).
scenario: {base: env1.yaml, start: [2.0, 3.0, -1.0], target: [0.0, 0.0, 2.5]}
method: lee
lee:
  reference_speed: 0.25
