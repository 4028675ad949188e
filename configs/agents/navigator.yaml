# The navigator's training (docs/navigator.md), shared by the per-method navigator presets:
# starts and targets over the whole tank in both media (task.start_sampling: tank), a buffer 5x
# the results preset's (250 000 transitions: the history of a training over the whole tank),
# and a kept checkpoint every 50 episodes for the choice on validation pairs (huauv select).
# Goal relabelling (agent.her) stays off: with the results preset's progress term it kept the
# env-1 DDPG from learning (results/navigator/, "Ablation").
task:
  start_sampling: tank
agent:
  buffer_size: 250000
train:
  keep_checkpoints_every: 50
