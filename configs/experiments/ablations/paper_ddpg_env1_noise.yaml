# Paper-preset ablation (results/paper_preset/): env-1 DDPG of the paper's preset with one
# results value, the OU noise schedule: sigma 0.3 decaying x0.995 per episode to 0.1.
base: ../table2/paper/ddpg_env1.yaml
agent: {noise_decay: 0.995, noise_sigma_min: 0.1}
