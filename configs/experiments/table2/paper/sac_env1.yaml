# Table II, env 1, the SAC paper preset (scripts/reproduce_table2.sh --preset paper).
base: ../../../agents/sac_paper.yaml
scenario: env1
train: {episodes: 1000}
