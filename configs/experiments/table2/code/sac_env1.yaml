# Table II, env 1, the SAC code preset (scripts/reproduce_table2.sh --preset code).
base: ../../../agents/sac_code.yaml
scenario: env1
train: {episodes: 1000}
