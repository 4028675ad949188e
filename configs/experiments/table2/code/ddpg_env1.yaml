# Table II, env 1, the DDPG code preset (scripts/reproduce_table2.sh --preset code).
base: ../../../agents/ddpg_code.yaml
scenario: env1
train: {episodes: 1000}
