# The SAC navigator on env 2 (results/navigator/; the paper's budget, 2500 episodes).
base: ../../agents/sac_navigator.yaml
scenario: env2
train: {episodes: 2500}
