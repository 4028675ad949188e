# Issue 33: does BF16 change learning? Env-1 DDPG and SAC of the results preset with
# agent.precision: bf16, seeds 0-3, each flown on both Table II tests as the committed fp32 seeds
# were (configs/sweeps/table2_seeds.yaml, results/table2_seeds.csv). Needs a CPU with AVX512_BF16.
# The *_fp32 arms retrain the fp32 side on the same streams (their evaluations must equal the
# committed seeds'), for the critic-loss curves side by side.
# Run it: scripts/workflow.sh configs/sweeps/bf16_learning.yaml OUT (docs/cluster.md).
seeds: "0-3"
tests: [air_water, water_air]
trials: 100
eval_seed: 1000
run_name: "{name}_s{seed}"
eval_name: "env{env}_{test}_{name}_s{seed}"
resources: {fill_cores: 2}
experiments:
  - {name: ddpg_env1_bf16, experiment: ablations/results_ddpg_env1_bf16.yaml, method: ddpg, env: 1, runtime: 240, cost: 12}
  - {name: sac_env1_bf16, experiment: ablations/results_sac_env1_bf16.yaml, method: sac, env: 1, runtime: 240, cost: 40}
  # The fp32 side retrained on the same streams, for the critic-loss curves side by side.
  - {name: ddpg_env1_fp32, experiment: ablations/results_ddpg_env1_fp32.yaml, method: ddpg, env: 1, runtime: 240, cost: 12}
  - {name: sac_env1_fp32, experiment: ablations/results_sac_env1_fp32.yaml, method: sac, env: 1, runtime: 240, cost: 40}
