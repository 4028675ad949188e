# Table II, env 1, the DDPG of results/ (scripts/reproduce_table2.sh, --preset results).
base: ../../agents/ddpg_results.yaml
scenario: env1
train: {episodes: 1000}
