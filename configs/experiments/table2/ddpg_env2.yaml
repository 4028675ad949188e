# Table II, env 2, the DDPG of results/ (scripts/reproduce_table2.sh, --preset results).
base: ../../agents/ddpg_results.yaml
scenario: env2
train: {episodes: 2500}
