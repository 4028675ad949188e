# Mirror augmentation on the env-2 SAC of results/ (results/mirror_augmented/): 4 training seeds,
# each flown on both Table II tests and their mirror images (y -> -y).
# Run it: scripts/workflow.sh configs/sweeps/mirror_sac_env2.yaml OUT (docs/cluster.md).
# Unaugmented seeds of the same training are the table2_seeds sweep's sac_env2 runs; evaluate
# them on the mirror tests with the config mirror/sac_env2_plain.yaml (same training identity).
seeds: 4
tests: [air_water, water_air, air_water_mirror, water_air_mirror]
trials: 100
eval_seed: 1000
keep_checkpoints_every: 100
run_name: "{name}_s{seed}"
eval_name: "env{env}_{test}_{method}_s{seed}"
experiments:
  - {name: sac_mirror_env2, experiment: mirror/sac_env2.yaml, method: sac, env: 2, runtime: 480}
