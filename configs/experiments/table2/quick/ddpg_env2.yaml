# Quick smoke variant of table2/ddpg_env2.yaml (configs/sweeps/table2_quick.yaml,
# scripts/reproduce_table2.sh --quick; CTest): tiny networks, a few short episodes.
scenario: env2
method: ddpg
agent: {actor_hidden: [32, 32], critic_hidden: [32, 32], batch_size: 32, buffer_size: 5000, warmup: 64}
task: {max_steps: 60, train_arrival_radius: 0.5, progress_reward: 10.0}
train: {episodes: 5, checkpoint_every: 2}
