# The SAC of results/ (Table II): the code preset trained at the test's arrival radius, 0.25 m
# (at the code's 0.5 m the env-1 SAC mean policy circled the target 0.5-0.6 m away and reached
# only 51 % water->air), with a Huber critic loss (delta 1, as the DDPG's): with MSE the env-2
# SAC critics drift in every run (results/ablations.md, "Critic loss").
base: sac_code.yaml
agent:
  critic_loss: huber
task:
  train_arrival_radius: 0.25
