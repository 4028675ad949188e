# Table II, env 2, the DDPG paper preset (scripts/reproduce_table2.sh --preset paper).
base: ../../../agents/ddpg_paper.yaml
scenario: env2
train: {episodes: 2500}
