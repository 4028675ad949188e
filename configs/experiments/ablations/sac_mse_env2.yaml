# Critic-loss ablation (results/ablations.md, "Critic loss"; --preset mse of
# scripts/reproduce_table2.sh): the SAC of results/ with the MSE loss of the authors' SAC code.
base: ../table2/sac_env2.yaml
agent: {critic_loss: mse}
