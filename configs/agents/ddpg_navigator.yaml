# The DDPG navigator (docs/navigator.md): the results preset (Table II's DDPG) trained with the
# navigator's training distribution and checkpoint choice (relabelling stays off: navigator.yaml).
base: [ddpg_results.yaml, navigator.yaml]
