# Temperature ablation of sac_mse_env2.yaml (results/ablations.md): a fixed temperature alpha =
# 0.05 instead of the automatic one. In the automatic run the env-2 alpha rose from about 0.06
# to 0.2-0.28 after episode 1250 while training arrivals fell from 0.39 to 0.07 per episode.
base: sac_mse_env2.yaml
agent: {alpha_lr: 0.0, init_alpha: 0.05}
