# Table II, env 2, the SAC code preset (scripts/reproduce_table2.sh --preset code).
base: ../../../agents/sac_code.yaml
scenario: env2
train: {episodes: 2500}
