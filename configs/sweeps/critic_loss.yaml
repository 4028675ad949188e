# Critic loss of the env-2 SAC (results preset): MSE against Huber, 10 training seeds each.
# Run it: scripts/workflow.sh configs/sweeps/critic_loss.yaml OUT (format: docs/cluster.md "Sweep spec").
# Runs: OUT/train/sac_env2-critic_loss=mse_s3/ etc.; evals OUT/eval/<run>_<test>.h5; huauv report
# OUT gives one row per config and test.
seeds: 0-9
tests: [air_water, water_air]
trials: 100
eval_seed: 1000
experiments:
  - {name: sac_env2, experiment: table2/sac_env2.yaml, runtime: 480}
grid:
  agent.critic_loss: [mse, huber]
