# Scenario env 2 (docs/model.md §1): env 1 plus 4 static drilling risers, radius 0.6, from the
# floor to z = 5.4. Its Table II tests keep env 1's air pose and move the water pose; the
# tests merge key by key over env 1's, so each coordinate is written once.
base: env1
name: env2
risers:
  - {x: 2.0, y: 2.0, radius: 0.6, z_min: -1.4, z_max: 5.4}
  - {x: -2.0, y: -2.0, radius: 0.6, z_min: -1.4, z_max: 5.4}
  - {x: 2.0, y: -2.0, radius: 0.6, z_min: -1.4, z_max: 5.4}
  - {x: -2.0, y: 2.0, radius: 0.6, z_min: -1.4, z_max: 5.4}
tests:
  air_water: {target: &water [3.6, -2.4, -1.0]}
  water_air: {start: *water}
