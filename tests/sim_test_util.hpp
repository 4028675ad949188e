// Shared by the tests/test_sim_*.cpp files: every simulator parameter at its docs/model.md default.
#pragma once
#include "sim/simulator.hpp"

namespace huauv::test {

// The simulator's part of an experiment config, in env 1.
struct Cfg : ExperimentConfig {
  Cfg() { scenario = scenario_env1(); }
  Simulator make() const { return Simulator(scenario, sim, vehicle, medium, wind, current, sensor); }
};

// The same with the wind off, for tests against wind-free analytic solutions.
struct CalmCfg : Cfg {
  CalmCfg() { wind.enabled = false; }
};

inline Vector4 all(double w) { return Vector4::Constant(w); }

}  // namespace huauv::test
