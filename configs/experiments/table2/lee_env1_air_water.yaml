# Table II, env 1, Air-Water, LEE baseline (docs/model.md §4-§5), with the default 0.25 m/s
# trajectory reference (lee.reference_speed, docs/configs.md "Defaults").
scenario: {base: env1, test: air_water}
method: lee
