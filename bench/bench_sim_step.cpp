// Cost of one physics step and one 20-beam range scan (performance target, docs/model.md §8: a whole env step
// = 20 physics steps + 20 controller calls + 1 scan at >= 10 000 env steps/s on one core).
#include <benchmark/benchmark.h>

#include "sim/simulator.hpp"

namespace {

using namespace huauv;

Simulator make(const Scenario& sc) {
  return Simulator(sc, SimParams{}, VehicleParams{}, MediumParams{}, WindParams{}, CurrentParams{},
                   SensorParams{});
}

// Hovering with small command variations, wind on (default), re-placed at the start every
// 2 s so that the body stays inside the tank.
void step_loop(benchmark::State& st, const Scenario& sc, double z) {
  Simulator sim = make(sc);
  const Vector3 start(0.0, 0.0, z);
  sim.reset(start, 0.0, 1);
  const double h = sim.hover_rotor_speed();
  long k = 0;
  for (auto _ : st) {
    const double d = (k & 7) * 0.5;
    sim.step(Vector4(h + d, h - d, h + 0.5 * d, h - 0.5 * d));
    if (++k % 200 == 0) sim.reset(start, 0.0, static_cast<std::uint64_t>(k));
    benchmark::DoNotOptimize(sim.state().position);
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_StepAir(benchmark::State& st) { step_loop(st, scenario_env2(), 2.5); }
void BM_StepWater(benchmark::State& st) { step_loop(st, scenario_env2(), -0.7); }
// Near a wall: the contact pre-check passes and dCollide runs every step.
void BM_StepNearWall(benchmark::State& st) {
  Simulator sim = make(scenario_env1());
  const Vector3 start(4.6, 0.0, 2.5);
  sim.reset(start, 0.0, 1);
  const double h = sim.hover_rotor_speed();
  long k = 0;
  for (auto _ : st) {
    sim.step(Vector4(h, h, h, h));
    if (++k % 200 == 0) sim.reset(start, 0.0, 1);
    benchmark::DoNotOptimize(sim.state().position);
  }
}

void scan_loop(benchmark::State& st, const Scenario& sc, const Vector3& pos) {
  Simulator sim = make(sc);
  sim.reset(pos, 0.3, 1);
  for (int i = 0; i < 10; ++i) sim.step(Vector4::Constant(sim.hover_rotor_speed() + 3.0 * i));
  for (auto _ : st) {
    RangeScan s = sim.range_scan();
    benchmark::DoNotOptimize(s);
  }
}

void BM_RangeScanEnv1(benchmark::State& st) { scan_loop(st, scenario_env1(), Vector3(0, 0, 2.5)); }
void BM_RangeScanEnv2(benchmark::State& st) { scan_loop(st, scenario_env2(), Vector3(0, 0, 2.5)); }
void BM_RangeScanEnv2Water(benchmark::State& st) {
  scan_loop(st, scenario_env2(), Vector3(3.6, -2.4, -1.0));
}

// 20 physics steps + 1 scan (an env step without the controller).
void BM_EnvStepNoController(benchmark::State& st) {
  Simulator sim = make(scenario_env2());
  const Vector3 start(0.0, 0.0, 2.5);
  sim.reset(start, 0.0, 1);
  const double h = sim.hover_rotor_speed();
  long k = 0;
  for (auto _ : st) {
    for (int i = 0; i < 20; ++i) sim.step(Vector4(h + 1.0, h - 1.0, h, h));
    RangeScan s = sim.range_scan();
    benchmark::DoNotOptimize(s);
    if (++k % 10 == 0) sim.reset(start, 0.0, static_cast<std::uint64_t>(k));
  }
  st.SetItemsProcessed(st.iterations());
}

BENCHMARK(BM_StepAir);
BENCHMARK(BM_StepWater);
BENCHMARK(BM_StepNearWall);
BENCHMARK(BM_RangeScanEnv1);
BENCHMARK(BM_RangeScanEnv2);
BENCHMARK(BM_RangeScanEnv2Water);
BENCHMARK(BM_EnvStepNoController);

}  // namespace
