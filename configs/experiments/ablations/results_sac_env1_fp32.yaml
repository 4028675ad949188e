# Issue 33's learning check, the fp32 side retrained (results/bf16_learning/): the Table II env-1
# SAC config on the streams of the committed fp32 seeds (task.rng_streams: 1), so that its
# training files give the critic-loss curves beside the bf16 runs', and its evaluations must
# equal the committed seeds' (results/table2_seeds.csv).
base: ../table2/sac_env1.yaml
task: {rng_streams: 1}
