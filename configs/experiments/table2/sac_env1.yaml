# Table II, env 1, the SAC of results/ (scripts/reproduce_table2.sh, --preset results).
base: ../../agents/sac_results.yaml
scenario: env1
train: {episodes: 1000}
