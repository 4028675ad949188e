# The ablation of results/navigator/ (docs/navigator.md), on env-1 DDPG: relabelling alone,
# checkpoint choice alone, whole-tank targets from the fixed start, the navigator with
# relabelling, and the navigator with half its starts and targets along the walls (env 1, and
# env 2 on the env-2 navigator's budget); on env-2 SAC: relabelling alone, checkpoint choice
# alone, and the navigator with relabelling (all together). Each run's checkpoint is chosen on
# the validation pairs; the navigator itself (whole-tank sampling with the choice; its final
# checkpoint is whole-tank sampling alone) and the headline preset are the other arms
# (configs/sweeps/navigator_env*.yaml, models/).
# Run it: scripts/workflow.sh configs/sweeps/navigator_ablation.yaml OUT (docs/cluster.md).
seeds: 4
tests: [air_water, water_air]
trials: 100
eval_seed: 1000
run_name: "{name}_s{seed}"
eval_name: "env{env}_{test}_{name}_s{seed}"
resources: {fill_cores: 1}
select: {pairs: 50, seed: 777}
experiments:
  - {name: abl_ddpg_env1_her, experiment: navigator/ablations/ddpg_env1_her.yaml, method: ddpg, env: 1, runtime: 240, cost: 20}
  - {name: abl_ddpg_env1_select, experiment: navigator/ablations/ddpg_env1_select.yaml, method: ddpg, env: 1, runtime: 240, cost: 20}
  - {name: abl_ddpg_env1_wide, experiment: navigator/ablations/ddpg_env1_wide.yaml, method: ddpg, env: 1, runtime: 240, cost: 20}
  - {name: abl_ddpg_env1_her_tank, experiment: navigator/ablations/ddpg_env1_her_tank.yaml, method: ddpg, env: 1, runtime: 240, cost: 20}
  - {name: abl_ddpg_env1_edge, experiment: navigator/ablations/ddpg_env1_edge.yaml, method: ddpg, env: 1, runtime: 240, cost: 20}
  - {name: abl_ddpg_env2_edge, experiment: navigator/ablations/ddpg_env2_edge.yaml, method: ddpg, env: 2, runtime: 480, cost: 30}
  - {name: abl_sac_env2_her, experiment: navigator/ablations/sac_env2_her.yaml, method: sac, env: 2, runtime: 480, cost: 70}
  - {name: abl_sac_env2_select, experiment: navigator/ablations/sac_env2_select.yaml, method: sac, env: 2, runtime: 480, cost: 70}
  - {name: abl_sac_env2_her_tank, experiment: navigator/ablations/sac_env2_her_tank.yaml, method: sac, env: 2, runtime: 480, cost: 70}
