# Table II, env 2, the SAC of results/ (scripts/reproduce_table2.sh, --preset results).
base: ../../agents/sac_results.yaml
scenario: env2
train: {episodes: 2500}
