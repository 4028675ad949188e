# The training reward of the code and results presets (docs/model.md §5, §8: "choose noise that
# learns, and record it"): a training arrival radius of 0.5 m (the authors' code) and a progress
# term of 10 per metre of distance gained. Training only: the test is the paper's sparse
# protocol at 0.25 m.
task:
  train_arrival_radius: 0.5
  progress_reward: 10.0
