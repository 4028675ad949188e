# Lever (results/navigator/): the env-2 DDPG navigator with its learning rates falling linearly
# to a tenth over the 2500 episodes (agent.lr_decay_to). The constant-rate runs peak at episodes
# 1300-1800 and end 4-21 map points lower (results/navigator/selection_env2/).
base: ../ddpg_env2.yaml
agent:
  lr_decay_to: 0.1
