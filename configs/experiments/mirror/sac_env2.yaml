# The env-2 SAC of results/ trained with mirror augmentation (docs/mirror_augmentation.md):
# every transition is also stored reflected in y. Beyond the paper, so not a Table II row
# (results/mirror_augmented/). Besides Table II's two tests it flies their mirror images
# (y -> -y), so both sides of each test are measured.
base: ../table2/sac_env2.yaml
agent: {mirror_augmentation: true}
scenario:
  tests:
    air_water_mirror: {start: &air [0.0, 0.0, 2.5], target: &water_m [3.6, 2.4, -1.0]}
    water_air_mirror: {start: *water_m, target: *air}
