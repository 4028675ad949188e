// `huauv eval --grid` (lib/experiment/eval/eval_grid.hpp): the grid's geometry against the scenario
// (docs/model.md §1), its Table II pairs bit for bit against `huauv eval`, bad GRIDSPECs, and
// an interrupted grid.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli_test_util.hpp"
#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/eval/eval_grid.hpp"
#include "io/h5_output.hpp"

namespace fs = std::filesystem;
using namespace huauv;
using huauv::test::CmdResult;

namespace {

const std::string kBin = HUAUV_BINARY;
CmdResult run(const std::string& args) { return huauv::test::run_huauv(args); }
fs::path tmp(const std::string& name) { return huauv::test::tmp_path("huauv_grid_", name); }
std::string cfg(const std::string& name) { return std::string(HUAUV_SOURCE_DIR) + "/configs/experiments/table2/" + name; }
ExperimentConfig load(const std::string& name) { return load_config(cfg(name)); }

double dist_to_segment(double px, double py, double ax, double ay, double bx, double by) {
  const double vx = bx - ax, vy = by - ay;
  const double t = std::clamp(((px - ax) * vx + (py - ay) * vy) / (vx * vx + vy * vy), 0.0, 1.0);
  return std::hypot(px - ax - t * vx, py - ay - t * vy);
}

// The invariants every grid keeps: cells at the clearance from walls and risers (the named
// tests' cells only inside the tank and outside the risers, as the config checks them), every
// pair from one medium to the other with the whole arrival ball of its target on the target's
// side of the surface, and each named test exactly once per direction it flies.
void check_invariants(const ExperimentConfig& c, const Grid& g) {
  const Scenario& s = c.scenario;
  const double w = s.tank_half_width, ar = c.task.arrival_radius;
  for (const GridCell& cell : g.cells) {
    const double margin = cell.source == GridCellSource::test ? 0.0 : g.clearance;
    EXPECT_LE(std::fabs(cell.x), w - margin + 1e-9) << cell.x;
    EXPECT_LE(std::fabs(cell.y), w - margin + 1e-9) << cell.y;
    for (const Riser& r : s.risers)
      EXPECT_GE(std::hypot(cell.x - r.x, cell.y - r.y), r.radius + margin - 1e-9) << cell.x << ", " << cell.y;
  }
  for (const GridPair& p : g.pairs) {
    const bool aw = p.direction == GridDirection::air_water;
    const Vec3d& air = aw ? p.start : p.target;
    const Vec3d& water = aw ? p.target : p.start;
    EXPECT_GT(air[2] - ar, 0.0);
    EXPECT_LT(air[2] + ar, s.ceiling_z);
    EXPECT_LE(water[2] + ar, 0.0);
    EXPECT_GT(water[2] - ar, s.floor_z + c.task.floor_margin);
  }
  for (std::size_t t = 0; t < s.tests.size(); ++t) {
    int n = 0;
    for (const GridPair& p : g.pairs) n += p.test == static_cast<int>(t);
    EXPECT_EQ(n, 1) << s.tests[t].name;
  }
}

// The first scan of a vehicle at rest at p (yaw 0): what the simulator makes of a pose.
double first_scan(const ExperimentConfig& c, const Vec3d& p) {
  NavEnv env(c);
  env.reset(Vector3(p[0], p[1], p[2]), 0.0, Vector3(0, 0, 2.5), 1);
  return env.episode().scan.min();
}

}  // namespace

// env 1 with the defaults: clearance 0.6 + 0.25 = 0.85 m leaves |x|, |y| <= 4.05, so the 1 m
// lattice is 9 x 9 = 81 cells; Table II's water pose (2, 3, -1) is one of them.
TEST(GridGeometry, Env1DefaultIsTheFullLattice) {
  const ExperimentConfig c = load("lee_env1_air_water.yaml");
  const Grid g = make_grid(c, GridSpec{});
  EXPECT_DOUBLE_EQ(g.clearance, 0.85);
  EXPECT_EQ(g.cells.size(), 81u);
  EXPECT_EQ(g.pairs.size(), 162u);
  EXPECT_EQ(g.riser_sides_dropped, 0);
  EXPECT_EQ(g.air, (Vec3d{0, 0, 2.5}));
  EXPECT_EQ(g.water, (Vec3d{2, 3, -1}));
  check_invariants(c, g);
  for (const GridCell& cell : g.cells) {
    EXPECT_EQ(cell.source, GridCellSource::lattice);
    EXPECT_EQ(cell.x, std::round(cell.x));
    EXPECT_EQ(cell.y, std::round(cell.y));
  }
  // At 0.1 m, 20 * 0.1 is not exactly 2.0: the Table II pairs must still be exactly its poses.
  GridSpec fine;
  fine.spacing = 0.1;
  const Grid h = make_grid(c, fine);
  EXPECT_EQ(h.cells.size(), 81u * 81u);  // |k| <= 40
  check_invariants(c, h);
}

// env 2: a lattice cell within 0.6 + 0.85 = 1.45 m of a riser axis is left out; around (2, 2)
// those are the 9 cells of [1, 3]^2 (the corners are 1.41 m away), so 81 - 4 * 9 = 45 remain.
// Every riser gets its 4 sides, and (3.6, -2.4), off the lattice, is added: 45 + 16 + 1 = 62.
TEST(GridGeometry, Env2HasBothSidesOfEveryRiser) {
  const ExperimentConfig c = load("lee_env2_water_air.yaml");
  const Grid g = make_grid(c, GridSpec{});
  check_invariants(c, g);
  int lattice = 0, sides = 0, tests = 0;
  for (const GridCell& cell : g.cells) {
    lattice += cell.source == GridCellSource::lattice;
    sides += cell.source == GridCellSource::riser_side;
    tests += cell.source == GridCellSource::test;
  }
  EXPECT_EQ(lattice, 45);
  EXPECT_EQ(sides, 16);
  EXPECT_EQ(tests, 1);
  EXPECT_EQ(g.pairs.size(), 124u);
  const auto& risers = c.scenario.risers;
  for (std::size_t i = 0; i < risers.size(); ++i) {
    const Riser& r = risers[i];
    int seen[4] = {0, 0, 0, 0};
    for (const GridCell& cell : g.cells) {
      if (cell.riser != static_cast<int>(i)) continue;
      ++seen[static_cast<int>(cell.side)];
      // At the clearance from this riser's surface, exactly.
      EXPECT_NEAR(std::hypot(cell.x - r.x, cell.y - r.y), r.radius + g.clearance, 1e-12);
      // The far side is in the riser's shadow seen from the air pose (the straight line
      // crosses the riser); the near side is not.
      const double d = dist_to_segment(r.x, r.y, g.air[0], g.air[1], cell.x, cell.y);
      if (cell.side == RiserSide::far) {
        EXPECT_LT(d, r.radius);
      }
      if (cell.side == RiserSide::near) {
        EXPECT_GT(d, r.radius);
        EXPECT_LT(std::hypot(cell.x - g.air[0], cell.y - g.air[1]), std::hypot(r.x - g.air[0], r.y - g.air[1]));
      }
    }
    for (int k = 0; k < 4; ++k) EXPECT_EQ(seen[k], 1) << "riser " << i << " side " << k;
  }
}

// `vary: target`: water -> air flies from the fixed water pose to air targets at the air pose's
// height; a 2 m lattice (|k| <= 2) loses only the 4 riser axes: 25 - 4 = 21, + 16 sides + the
// Table II water pose, and the air pose (0, 0) is a lattice cell.
TEST(GridGeometry, VaryTargetAndSpacing) {
  const ExperimentConfig c = load("lee_env2_air_water.yaml");
  GridSpec spec;
  spec.spacing = 2.0;
  spec.vary = GridVary::target;
  const Grid g = make_grid(c, spec);
  check_invariants(c, g);
  EXPECT_EQ(g.cells.size(), 21u + 16u + 1u);
  for (const GridPair& p : g.pairs)
    if (p.direction == GridDirection::water_air) {
      EXPECT_EQ(p.start, (Vec3d{3.6, -2.4, -1.0}));
      EXPECT_EQ(p.target[2], 2.5);
    }
  spec.riser_sides = false;
  spec.directions = {GridDirection::water_air};
  spec.clearance = 0.0;  // |k| <= 2 still; the axes themselves are inside the risers
  const Grid h = make_grid(c, spec);
  EXPECT_EQ(h.cells.size(), 21u + 1u);
  EXPECT_EQ(h.pairs.size(), h.cells.size());
}

TEST(GridSpecParse, EveryKeyAndItsErrors) {
  const GridSpec s = parse_grid_spec(
      "{spacing: 0.5, clearance: 1, air: [1, 0, 2], water: [0, 1, -0.5], vary: target, directions: [water_air], "
      "riser_sides: false, trials: 7}");
  EXPECT_EQ(s.spacing, 0.5);
  EXPECT_EQ(*s.clearance, 1.0);
  EXPECT_EQ(*s.air, (Vec3d{1, 0, 2}));
  EXPECT_EQ(*s.water, (Vec3d{0, 1, -0.5}));
  EXPECT_EQ(s.vary, GridVary::target);
  EXPECT_EQ(s.directions, std::vector<GridDirection>{GridDirection::water_air});
  EXPECT_FALSE(s.riser_sides);
  EXPECT_EQ(s.trials, 7);
  auto error_of = [](const std::string& spec) {
    try {
      parse_grid_spec(spec);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("{spacing: 0}").find("spacing: must be > 0"), std::string::npos);
  EXPECT_NE(error_of("{spacing: abc}").find("spacing: expected a finite number"), std::string::npos);
  EXPECT_NE(error_of("{clearance: -1}").find("clearance"), std::string::npos);
  EXPECT_NE(error_of("{trials: 0}").find("trials"), std::string::npos);
  EXPECT_NE(error_of("{trials: 2.5}").find("trials"), std::string::npos);
  EXPECT_NE(error_of("{air: [1, 2]}").find("air: expected a list"), std::string::npos);
  EXPECT_NE(error_of("{vary: start}").find("vary"), std::string::npos);
  EXPECT_NE(error_of("{directions: [air_water, air_water]}").find("given twice"), std::string::npos);
  EXPECT_NE(error_of("{directions: []}").find("directions"), std::string::npos);
  EXPECT_NE(error_of("{spacin: 1}").find("spacin: unknown key"), std::string::npos);
  EXPECT_NE(error_of("{spacing: [1}").find("grid spec --grid"), std::string::npos);
  EXPECT_NE(error_of("no_such_grid.yaml").find("no such file"), std::string::npos);
  const auto file = tmp("bad.yaml");
  std::ofstream(file) << "spacing: 2\ntrials: -3\n";
  const std::string e = error_of(file.string());
  EXPECT_NE(e.find(file.string() + ":2:"), std::string::npos) << e;
  EXPECT_NE(e.find("trials"), std::string::npos) << e;
}

TEST(GridSpecParse, ADuplicateKeyIsRefusedNamingBothPlaces) {
  auto error_of = [](const std::string& spec) {
    try {
      parse_grid_spec(spec);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("{spacing: 1, spacing: 2}"),
            "grid spec --grid '{spacing: 1, spacing: 2}':1:14: spacing: duplicate key, already given at "
            "--grid '{spacing: 1, spacing: 2}':1:2 (YAML keys must be unique; remove one)");
  const auto file = tmp("dup.yaml");
  std::ofstream(file) << "trials: 2\nspacing: 2\ntrials: 3\n";
  EXPECT_EQ(error_of(file.string()), "grid spec " + file.string() + ":3:1: trials: duplicate key, already given at " +
                                         file.string() + ":1:1 (YAML keys must be unique; remove one)");
}

TEST(GridGeometry, PosesThatCannotBeUsedAreRefused) {
  const ExperimentConfig c = load("lee_env2_air_water.yaml");
  auto error_of = [&](GridSpec s) {
    try {
      make_grid(c, s);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  GridSpec s;
  s.water = Vec3d{1, 1, -0.1};  // its arrival ball reaches the surface
  EXPECT_NE(error_of(s).find("water: z = -0.1"), std::string::npos);
  s.water = Vec3d{1, 1, -1.2};  // within the floor margin's arrival radius
  EXPECT_NE(error_of(s).find("water"), std::string::npos);
  s = GridSpec{};
  s.air = Vec3d{2, 2, 2};
  EXPECT_NE(error_of(s).find("air: (2, 2, 2) is inside riser 0"), std::string::npos);
  s.air = Vec3d{0, 0, 4.7};
  EXPECT_NE(error_of(s).find("air: z = 4.7"), std::string::npos);
  s.air = Vec3d{6, 0, 2};
  EXPECT_NE(error_of(s).find("outside the tank"), std::string::npos);
  s = GridSpec{};
  s.clearance = 5.0;
  EXPECT_NE(error_of(s).find("clearance"), std::string::npos);
  s = GridSpec{};
  s.spacing = 0.01;
  EXPECT_NE(error_of(s).find("cells"), std::string::npos);
  ExperimentConfig bare = c;
  bare.scenario.tests.clear();
  EXPECT_THROW(make_grid(bare, GridSpec{}), ConfigError);
}

// A fixed pose within task.collision_range of a riser's surface: (-2.5, 1.5) is sqrt(0.5) m from
// riser 3's axis at (-2, 2), 0.107 m from its surface. Its first scan reads below the collision
// range (the simulator's own geometry), so every trial from it would be a collision at once:
// refused, naming the key and the riser. 0.65 m out on the same line is accepted, and its first
// scan is clear.
TEST(GridGeometry, AFixedPoseWithinTheCollisionRangeIsRefused) {
  const ExperimentConfig c = load("lee_env2_air_water.yaml");
  const double cr = c.task.collision_range;
  GridSpec s;
  s.air = Vec3d{-2.5, 1.5, 3.0};
  EXPECT_LT(first_scan(c, *s.air), cr);
  try {
    make_grid(c, s);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("grid: air: (-2.5, 1.5, 3) is 0.107 m from the surface of riser 3 at (-2, 2), "
                                          "radius 0.6, within task.collision_range (0.6 m)", 0), 0u)
        << e.what();
  }
  const double out = (0.6 + 0.65) / std::sqrt(2.0);
  s.air = Vec3d{-2.0 - out, 2.0 - out, 3.0};
  EXPECT_GE(first_scan(c, *s.air), cr);
  EXPECT_NO_THROW(make_grid(c, s));
  // A wall is an obstacle too: 0.4 m from x = 4.9.
  s = GridSpec{};
  s.water = Vec3d{4.5, 0.0, -1.0};
  EXPECT_LT(first_scan(c, *s.water), cr);
  try {
    make_grid(c, s);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("grid: water: (4.5, 0, -1) is 0.4 m from the tank wall at x = 4.9"),
              std::string::npos)
        << e.what();
  }
}

// A riser spans its z range only, for the grid as for the config: above a stub that ends under
// water, the default air pose (0, 0, 2.5) is free space (its first scan is clear), and the grid
// takes it. The grid's own check once refused it as "inside riser 0".
TEST(GridGeometry, RisersSpanTheirZRangeAsTheConfigSays) {
  const ExperimentConfig c = parse_config(
      "scenario: {base: env1, risers: [{x: 0, y: 0, radius: 0.6, z_min: -1.4, z_max: -0.5}]}\nmethod: lee\n", "stub.yaml");
  EXPECT_EQ(c.scenario.start, (Vec3d{0, 0, 2.5}));
  EXPECT_GE(first_scan(c, c.scenario.start), c.task.collision_range);
  const Grid g = make_grid(c, GridSpec{});
  EXPECT_EQ(g.air, (Vec3d{0, 0, 2.5}));
  check_invariants(c, g);
}

TEST(CliGrid, BadInputExitsTwoNamingTheOption) {
  CmdResult r = run("eval " + cfg("lee_env1_air_water.yaml") + " --grid '{spacing: 0}'");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("spacing"), std::string::npos) << r.out;
  r = run("eval " + cfg("lee_env1_air_water.yaml") + " --grid no_such_grid.yaml");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--grid no_such_grid.yaml: no such file"), std::string::npos) << r.out;
  r = run("eval " + cfg("lee_env1_air_water.yaml") + " --grid --start 1,1,1");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--grid: cannot be combined"), std::string::npos) << r.out;
  r = run("eval " + cfg("lee_env1_air_water.yaml") + " --grid '{water: [0, 0, -0.1]}'");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("water: z = -0.1"), std::string::npos) << r.out;
  r = run("eval " + cfg("lee_env1_air_water.yaml") + " --grid --trials 0");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--trials"), std::string::npos) << r.out;
  // As a new user would try it: an air pose 0.1 m from a riser of env 2. Refused, nothing written.
  const fs::path out = tmp("near_riser.h5");
  fs::remove(out);
  r = run("eval " + cfg("lee_env2_air_water.yaml") + " --grid '{air: [-2.5, 1.5, 3.0]}' --out " + out.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("grid: air: (-2.5, 1.5, 3) is 0.107 m from the surface of riser 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("task.collision_range"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

// A grid pair with a Table II pose is that test's evaluation, trial for trial: the same code
// path (run_eval) and the same seeds S + i. Both env-1 tests, against `huauv eval`.
TEST(CliGrid, TableTwoPairsAreBitIdenticalToHuauvEval) {
  const auto grid = tmp("g.h5");
  const CmdResult g = run("eval " + cfg("lee_env1_air_water.yaml") +
                          " --seed 1000 --out " + grid.string() + " --grid '{spacing: 4, trials: 2}'");
  ASSERT_EQ(g.rc, 0) << g.out;
  // 9 lattice cells (|k| <= 1 at 4 m) + the Table II water pose: 10 cells, 20 pairs.
  EXPECT_NE(g.out.find("grid: 10 cells (clearance 0.85 m), 20 pairs, 2 trials each (seeds 1000..1001)"), std::string::npos)
      << g.out;
  io::H5Reader f(grid.string());
  EXPECT_EQ(f.get_attr_int("/", "complete"), 1);
  EXPECT_EQ(f.get_attr_string("/", "kind"), "grid");
  EXPECT_EQ(f.get_attr_string("/", "tests"), "air_water,water_air");
  // Deterministic: a second run writes the same trials.
  const auto again = tmp("g2.h5");
  ASSERT_EQ(run("eval " + cfg("lee_env1_water_air.yaml") + " --seed 1000 --out " + again.string() +
                " --grid '{spacing: 4, trials: 2}'").rc, 0);
  io::H5Reader f2(again.string());
  EXPECT_EQ(f2.read_f64("/trials/min_distance"), f.read_f64("/trials/min_distance"));
  EXPECT_EQ(f2.read_f64("/trials/t_air"), f.read_f64("/trials/t_air"));
  const auto test = f.read_i64("/pairs/test");
  const auto pair_of_trial = f.read_i64("/trials/pair");
  const char* cols[] = {"success", "outcome", "collision_cause", "steps", "seed"};
  const char* fcols[] = {"t_air", "t_under", "final_distance"};
  for (const std::string name : {"air_water", "water_air"}) {
    const auto e = tmp(name + ".h5");
    const CmdResult r = run("eval " + cfg("lee_env1_" + name + ".yaml") + " --trials 2 --seed 1000 --no-trajectories --out " +
                            e.string());
    ASSERT_EQ(r.rc, 0) << r.out;
    io::H5Reader ev(e.string());
    const std::int64_t want = name == "air_water" ? 0 : 1;
    std::int64_t pair = -1;
    for (std::size_t p = 0; p < test.size(); ++p)
      if (test[p] == want) pair = static_cast<std::int64_t>(p);
    ASSERT_GE(pair, 0);
    std::vector<std::size_t> rows;
    for (std::size_t k = 0; k < pair_of_trial.size(); ++k)
      if (pair_of_trial[k] == pair) rows.push_back(k);
    ASSERT_EQ(rows.size(), 2u);
    for (const char* c : cols) {
      const auto a = ev.read_i64(std::string("/eval/") + c), b = f.read_i64(std::string("/trials/") + c);
      for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(a[i], b[rows[i]]) << name << " " << c;
    }
    for (const char* c : fcols) {
      const auto a = ev.read_f64(std::string("/eval/") + c), b = f.read_f64(std::string("/trials/") + c);
      for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(a[i], b[rows[i]]) << name << " " << c;  // bit for bit
    }
    // The wind is seeded (wind.enabled), so the comparison sees a mix-up of the trial seeds.
    const auto fd = ev.read_f64("/eval/final_distance");
    EXPECT_NE(fd[0], fd[1]) << name;
  }
  // The fractions in the attributes are those of /pairs.
  const auto dir = f.read_i64("/pairs/direction"), solved = f.read_i64("/pairs/solved");
  for (int d = 0; d < 2; ++d) {
    int n = 0, k = 0;
    for (std::size_t p = 0; p < dir.size(); ++p)
      if (dir[p] == d) ++n, k += static_cast<int>(solved[p]);
    const std::string name = d == 0 ? "air_water" : "water_air";
    EXPECT_EQ(n, 10);
    EXPECT_EQ(f.get_attr_int("/", "pairs_" + name), n);
    EXPECT_DOUBLE_EQ(f.get_attr_double("/", "solved_fraction_" + name), static_cast<double>(k) / n);
  }
}

TEST(CliGrid, InterruptedGridIsMarkedIncomplete) {
  const auto out = tmp("interrupted.h5");
  // 50 trials a pair, ten times the 5 that took 2.6 s in all on the AMD development machine, so
  // the signal at 1.5 s comes well before the grid's end.
  EXPECT_EQ(huauv::test::run_huauv_and_signal({"eval", cfg("lee_env1_water_air.yaml"), "--out", out.string(), "--grid",
                                         "{spacing: 0.5, trials: 50}"},
                                        SIGINT, 1500),
            130);
  ASSERT_TRUE(fs::exists(out));
  io::H5Reader f(out.string());
  EXPECT_EQ(f.get_attr_int("/", "complete"), 0);
  const std::int64_t pairs = f.get_attr_int("/", "pairs_completed");
  EXPECT_LT(pairs, f.get_attr_int("/", "pairs_requested"));
  EXPECT_EQ(f.get_attr_int("/", "trials_completed"), f.rows("/trials/success"));
  // Every pair row covers its trials; a pair cut short has fewer than trials_per_pair.
  const auto trials = f.read_i64("/pairs/trials");
  std::int64_t sum = 0;
  for (auto t : trials) sum += t;
  EXPECT_EQ(sum, f.rows("/trials/success"));
}

// The same for an agent (a 2-episode `quick` DDPG), deterministic and with eval.explore, whose
// policy noise is seeded per trial: the grid hands run_eval the policy hooks of `huauv eval`.
TEST(CliGrid, AgentTableTwoPairIsBitIdenticalToHuauvEval) {
  const auto run_dir = tmp("quick");
  const CmdResult t = run("train quick --episodes 2 --out " + run_dir.string());
  ASSERT_EQ(t.rc, 0) << t.out;
  const std::string ckpt = " --checkpoint " + (run_dir / "checkpoint.bin").string();
  for (const std::string set : {"", " --set eval.explore=true"}) {
    const auto grid = tmp("agent_grid.h5"), ev = tmp("agent_eval.h5");
    CmdResult r = run("eval quick" + ckpt + set + " --seed 1000 --out " + grid.string() +
                      " --grid '{spacing: 4, trials: 2, directions: [air_water]}'");
    ASSERT_EQ(r.rc, 0) << r.out;
    r = run("eval quick" + ckpt + set + " --seed 1000 --trials 2 --no-trajectories --out " + ev.string());
    ASSERT_EQ(r.rc, 0) << r.out;
    io::H5Reader f(grid.string()), e(ev.string());
    EXPECT_EQ(f.get_attr_string("/", "policy"), set.empty() ? "deterministic" : "explore");
    const auto test = f.read_i64("/pairs/test");
    const auto it = std::find(test.begin(), test.end(), 0);  // air_water
    ASSERT_NE(it, test.end());
    const std::int64_t pair = it - test.begin();
    const auto pair_of_trial = f.read_i64("/trials/pair");
    const auto fd = f.read_f64("/trials/final_distance"), efd = e.read_f64("/eval/final_distance");
    const auto steps = f.read_i64("/trials/steps"), esteps = e.read_i64("/eval/steps");
    std::size_t k = 0;
    for (std::size_t i = 0; i < pair_of_trial.size(); ++i)
      if (pair_of_trial[i] == pair) {
        ASSERT_LT(k, 2u);
        EXPECT_EQ(fd[i], efd[k]) << set;
        EXPECT_EQ(steps[i], esteps[k]) << set;
        ++k;
      }
    EXPECT_EQ(k, 2u);
  }
  // A learner that keeps training would make each pair depend on the ones before it.
  const CmdResult c = run("eval quick" + ckpt + " --set eval.continue_training=true --grid");
  EXPECT_EQ(c.rc, 2) << c.out;
  EXPECT_NE(c.out.find("--grid with eval.continue_training"), std::string::npos) << c.out;
}
