# The TD3 navigator on env 2 (results/navigator/): the DDPG navigator's preset with TD3's twin
# critics, delayed actor updates and target-policy smoothing (agent.policy_delay 2,
# target_noise 0.2, clipped at 0.5: Fujimoto et al. 2018). The env-2 DDPG navigators peak in
# mid-training and fall back by the end (their best checkpoints on the map at episodes 1300-1800
# of 2500); TD3 is the standard remedy for that instability. Measured in results/navigator/.
base: ddpg_env2.yaml
method: td3
