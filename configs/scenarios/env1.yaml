# Scenario env 1 (docs/model.md §1): the tank alone. Its tests are Table II's env-1 pair, the
# only place the coordinates are written (the anchors & and aliases * reuse them).
name: env1
tests:
  air_water: {start: &air [0.0, 0.0, 2.5], target: &water [2.0, 3.0, -1.0]}
  water_air: {start: *water, target: *air}
# The test an experiment flies (and trains from: training episodes start at its start) unless
# it names another: `scenario: {base: env1, test: water_air}`, or `huauv eval --test water_air`.
test: air_water
