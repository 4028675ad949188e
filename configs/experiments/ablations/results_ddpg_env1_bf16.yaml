# Issue 33's learning check (docs/speed.md, BF16 updates): env-1 DDPG of the results preset
# with BF16 products, against the committed fp32 seeds (results/table2_seeds.csv). Their random
# streams (task.rng_streams: 1, the streams of every run before issue 31) keep precision the
# one difference.
base: ../table2/ddpg_env1.yaml
agent: {precision: bf16}
task: {rng_streams: 1}
