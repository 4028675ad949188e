# Paper-preset ablation, the other way (results/paper_preset/): env-1 DDPG of the results
# preset with one paper value, 3x512 actor and critic.
base: ../table2/ddpg_env1.yaml
agent: {actor_hidden: [512, 512, 512], critic_hidden: [512, 512, 512]}
