# Teleport ablation of the env-2 SAC of results/ (results/ablations.md): the authors' code sends
# the vehicle back to the start pose after each training arrival.
base: ../table2/sac_env2.yaml
task: {teleport_on_arrival: true}
