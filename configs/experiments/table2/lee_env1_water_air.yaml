# Table II, env 1, Water-Air, LEE baseline (docs/model.md §4-§5), with the default 0.25 m/s
# trajectory reference (lee.reference_speed, docs/configs.md "Defaults").
scenario: {base: env1, test: water_air}
method: lee
