# Paper-preset ablation (results/paper_preset/): env-1 DDPG of the paper's preset with one
# results value, Adam lr 3e-4 for actor and critic.
base: ../table2/paper/ddpg_env1.yaml
agent: {actor_lr: 3.0e-4, critic_lr: 3.0e-4}
