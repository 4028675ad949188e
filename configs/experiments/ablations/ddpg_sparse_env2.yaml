# Reward ablation of the env-2 DDPG of results/ (results/ablations.md): the paper's sparse
# reward, without the training-only progress term.
base: ../table2/ddpg_env2.yaml
task: {progress_reward: 0.0}
