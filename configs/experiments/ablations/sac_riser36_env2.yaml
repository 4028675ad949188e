# Riser-height ablation of the env-2 SAC of results/ (results/ablations.md, "Env-2 SAC water ->
# air"): the four risers end at z = 3.6 instead of 5.4. Made with `sed` before configs composed.
base: ../table2/sac_env2.yaml
scenario:
  risers:
    - {x: 2.0, y: 2.0, radius: 0.6, z_min: -1.4, z_max: 3.6}
    - {x: -2.0, y: -2.0, radius: 0.6, z_min: -1.4, z_max: 3.6}
    - {x: 2.0, y: -2.0, radius: 0.6, z_min: -1.4, z_max: 3.6}
    - {x: -2.0, y: 2.0, radius: 0.6, z_min: -1.4, z_max: 3.6}
