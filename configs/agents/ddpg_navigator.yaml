# The DDPG navigator (docs/navigator.md): the results preset (Table II's DDPG) trained with the
# navigator's training distribution, relabelling and checkpoint choice.
base: [ddpg_results.yaml, navigator.yaml]
