# Paper-preset ablation, the other way (results/paper_preset/): env-1 DDPG of the results
# preset with one paper value, Adam lr 1e-3 for actor and critic.
base: ../table2/ddpg_env1.yaml
agent: {actor_lr: 1.0e-3, critic_lr: 1.0e-3}
