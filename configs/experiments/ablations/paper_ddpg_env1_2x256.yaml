# Paper-preset ablation (results/paper_preset/): env-1 DDPG of the paper's preset with one
# results value, 2x256 actor and critic.
base: ../table2/paper/ddpg_env1.yaml
agent: {actor_hidden: [256, 256], critic_hidden: [256, 256]}
