# The env-2 SAC of results/ as trained for Table II (no augmentation), with the mirror-image
# tests of mirror/sac_env2.yaml, so unaugmented seeds are evaluated on both sides as well.
base: ../table2/sac_env2.yaml
scenario:
  tests:
    air_water_mirror: {start: &air [0.0, 0.0, 2.5], target: &water_m [3.6, 2.4, -1.0]}
    water_air_mirror: {start: *water_m, target: *air}
