# The SAC navigator (docs/navigator.md): the results preset (Table II's SAC) trained with the
# navigator's training distribution, relabelling and checkpoint choice.
base: [sac_results.yaml, navigator.yaml]
