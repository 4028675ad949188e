# Table II, env 2, the SAC paper preset (scripts/reproduce_table2.sh --preset paper).
base: ../../../agents/sac_paper.yaml
scenario: env2
train: {episodes: 2500}
