# Paper-preset ablation, the other way (results/paper_preset/): env-1 DDPG of the results
# preset with one paper value, the OU noise schedule: sigma 0.3 decaying x0.999 per episode to 0.05.
base: ../table2/ddpg_env1.yaml
agent: {noise_decay: 0.999, noise_sigma_min: 0.05}
