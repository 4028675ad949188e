# Table II, env 1, the DDPG paper preset (scripts/reproduce_table2.sh --preset paper).
base: ../../../agents/ddpg_paper.yaml
scenario: env1
train: {episodes: 1000}
