# The navigator's training (docs/navigator.md), shared by the per-method navigator presets:
# starts and targets over the whole tank in both media (task.start_sampling: tank), goal
# relabelling with the "future" strategy and 4 goals a step (agent.her), a buffer 5x the
# results preset's so that it holds as many real transitions, and a kept checkpoint every
# 50 episodes for the choice on validation pairs (huauv select).
task:
  start_sampling: tank
agent:
  her: {strategy: future, k: 4}
  buffer_size: 250000
train:
  keep_checkpoints_every: 50
