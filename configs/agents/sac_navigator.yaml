# The SAC navigator (docs/navigator.md): the results preset (Table II's SAC) trained with the
# navigator's training distribution and checkpoint choice (relabelling stays off: navigator.yaml).
base: [sac_results.yaml, navigator.yaml]
