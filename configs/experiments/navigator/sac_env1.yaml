# The SAC navigator on env 1 (results/navigator/; the paper's budget, 1000 episodes).
base: ../../agents/sac_navigator.yaml
scenario: env1
train: {episodes: 1000}
