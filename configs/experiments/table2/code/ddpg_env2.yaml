# Table II, env 2, the DDPG code preset (scripts/reproduce_table2.sh --preset code).
base: ../../../agents/ddpg_code.yaml
scenario: env2
train: {episodes: 2500}
