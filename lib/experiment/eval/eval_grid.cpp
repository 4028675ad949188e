#include "experiment/eval/eval_grid.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include "config/config.hpp"
#include "config/geometry.hpp"
#include "experiment/log_tables.hpp"
#include "experiment/run_attrs.hpp"
#include "io/h5_output.hpp"

namespace huauv {

namespace {

// More cells than this is a spacing typo (0.1 m over the 9.8 m tank is about 9600).
constexpr int kMaxCells = 20000;
constexpr double kSameCell = 1e-9;  // m: two cells closer than this are one

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// --- GRIDSPEC parsing: every key named in its error, as the config parser does.

struct SpecReader {
  std::string source;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& why) const {
    const YAML::Mark m = n.Mark();
    std::string where = source;
    if (m.line >= 0) where += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
    throw ConfigError("grid spec " + where + ": " + key + ": " + why);
  }
  double real(const YAML::Node& n, const std::string& key) const {
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      fail(n, key, "expected a finite number");
    return v;
  }
  Vec3d vec3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, key, "expected a list [x, y, z]");
    return {real(n[0], key), real(n[1], key), real(n[2], key)};
  }
};

template <class T>
bool scalar_as(const YAML::Node& n, T& v) {
  return n.IsScalar() && YAML::convert<T>::decode(n, v);
}

bool in_air(const Vec3d& p) { return p[2] > 0.0; }  // the surface is z = 0 (docs/model.md §1)

}  // namespace

const char* grid_direction_name(GridDirection d) { return d == GridDirection::air_water ? "air_water" : "water_air"; }

GridSpec parse_grid_spec(const std::string& spec) {
  GridSpec g;
  if (spec.empty()) return g;
  SpecReader rd;
  YAML::Node root;
  try {
    if (spec.front() == '{') {
      rd.source = "--grid '" + spec + "'";
      root = YAML::Load(spec);
    } else {
      rd.source = spec;
      if (!std::filesystem::is_regular_file(spec))
        throw ConfigError("--grid " + spec + ": no such file (give a GRIDSPEC YAML file or an inline mapping '{spacing: 2}')");
      root = YAML::LoadFile(spec);
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError("grid spec " + rd.source + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (root.IsNull()) return g;
  if (!root.IsMap()) rd.fail(root, "grid", "expected a mapping of grid keys");
  // YAML 1.2 requires unique keys; yaml-cpp keeps both, and the loop below would take the last,
  // so a repeated key is refused naming both places, as config files are (config/text.cpp).
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : root) {
    std::string key;
    if (!scalar_as(kv.first, key)) rd.fail(kv.first, "grid", "a key must be a name");
    if (const auto [first, fresh] = seen.emplace(key, kv.first.Mark()); !fresh)
      rd.fail(kv.first, key,
              "duplicate key, already given at " + rd.source + ":" + std::to_string(first->second.line + 1) + ":" +
                  std::to_string(first->second.column + 1) + " (YAML keys must be unique; remove one)");
    const YAML::Node& v = kv.second;
    if (key == "spacing") {
      g.spacing = rd.real(v, key);
      if (!(g.spacing > 0)) rd.fail(v, key, "must be > 0 (m)");
    } else if (key == "clearance") {
      g.clearance = rd.real(v, key);
      if (*g.clearance < 0) rd.fail(v, key, "must be >= 0 (m)");
    } else if (key == "air") {
      g.air = rd.vec3(v, key);
    } else if (key == "water") {
      g.water = rd.vec3(v, key);
    } else if (key == "vary") {
      std::string s;
      if (!scalar_as(v, s) || (s != "water" && s != "target")) rd.fail(v, key, "expected water or target");
      g.vary = s == "water" ? GridVary::water : GridVary::target;
    } else if (key == "directions") {
      if (!v.IsSequence() || v.size() == 0) rd.fail(v, key, "expected a non-empty list of air_water, water_air");
      g.directions.clear();
      for (const auto& e : v) {
        std::string s;
        if (!scalar_as(e, s) || (s != "air_water" && s != "water_air")) rd.fail(e, key, "expected air_water or water_air");
        const GridDirection d = s == "air_water" ? GridDirection::air_water : GridDirection::water_air;
        if (std::find(g.directions.begin(), g.directions.end(), d) != g.directions.end()) rd.fail(e, key, s + " given twice");
        g.directions.push_back(d);
      }
    } else if (key == "riser_sides") {
      if (!scalar_as(v, g.riser_sides)) rd.fail(v, key, "expected true or false");
    } else if (key == "trials") {
      long long t = 0;
      if (!scalar_as(v, t) || t < 1 || t > 100000) rd.fail(v, key, "expected a whole number of trials per pair in [1, 100000]");
      g.trials = static_cast<int>(t);
    } else {
      rd.fail(kv.first, key,
              "unknown key (grid keys: spacing, clearance, air, water, vary, directions, riser_sides, trials)");
    }
  }
  return g;
}

Grid make_grid(const ExperimentConfig& cfg, const GridSpec& spec) {
  const Scenario& s = cfg.scenario;
  const double ar = cfg.task.arrival_radius;
  Grid g;
  g.spacing = spec.spacing;
  g.vary = spec.vary;
  g.trials = spec.trials;
  // Default clearance: every point of a target's arrival ball (radius arrival_radius) is then at
  // least collision_range from every wall and riser surface, so arriving never needs a scan
  // that already counts as a collision (docs/model.md §5.2). It exceeds the collision box's
  // half-diagonal (0.33 m), so no cell puts the vehicle in contact either.
  g.clearance = spec.clearance.value_or(cfg.task.collision_range + ar);
  const double half = s.tank_half_width - g.clearance;
  if (half < 0)
    throw ConfigError("grid: clearance " + num(g.clearance) + " leaves no room in the tank (half width " +
                      num(s.tank_half_width) + ")");

  // The fixed poses: by default those of the first named test between air and water (Table II's).
  std::optional<Vec3d> air = spec.air, water = spec.water;
  for (const ScenarioTest& t : s.tests) {
    if (air && water) break;
    if (in_air(t.start) && !in_air(t.target)) {
      if (!air) air = t.start;
      if (!water) water = t.target;
    } else if (!in_air(t.start) && in_air(t.target)) {
      if (!air) air = t.target;
      if (!water) water = t.start;
    }
  }
  if (!air || !water)
    throw ConfigError("grid: " + test_names(s) + " between air and water; set the grid keys air and water");
  g.air = *air;
  g.water = *water;
  // A pose must be a pose of the scenario (config/geometry.hpp) at least task.collision_range
  // from every wall and riser surface, where a scan is a collision, and have its whole arrival
  // ball on its side of the surface and inside the floor margin and the ceiling, since each is
  // a target.
  auto check_fixed = [&](const std::string& key, const Vec3d& p, bool air_side) {
    const double cr = cfg.task.collision_range;
    if (const PoseCheck f = check_pose(s, p, cr)) {
      std::string why = "grid: " + key + ": " + f.text;
      if (f.fault == PoseFault::near_wall || f.fault == PoseFault::near_riser)
        why += ", within task.collision_range (" + num(cr) + " m): a scan there is a collision, so every trial starting "
               "there collides at once; give a pose at least " + num(cr) + " m from every wall and riser surface";
      throw ConfigError(why);
    }
    if (air_side && !(p[2] - ar > 0.0 && p[2] + ar < s.ceiling_z))
      throw ConfigError("grid: " + key + ": z = " + num(p[2]) + " must lie in (" + num(ar) + ", " + num(s.ceiling_z - ar) +
                        "): in air, an arrival radius (task.arrival_radius) from the surface and the ceiling");
    const double low = s.floor_z + cfg.task.floor_margin + ar;
    if (!air_side && !(p[2] + ar <= 0.0 && p[2] > low))
      throw ConfigError("grid: " + key + ": z = " + num(p[2]) + " must lie in (" + num(low) + ", " + num(-ar) +
                        "]: under water, an arrival radius from the surface and the floor margin");
  };
  check_fixed("air", g.air, true);
  check_fixed("water", g.water, false);

  auto clear = [&](double x, double y) {
    if (std::fabs(x) > half + kSameCell || std::fabs(y) > half + kSameCell) return false;
    for (const Riser& r : s.risers)
      if (std::hypot(x - r.x, y - r.y) < r.radius + g.clearance - kSameCell) return false;
    return true;
  };
  auto find = [&](double x, double y) {
    for (std::size_t i = 0; i < g.cells.size(); ++i)
      if (std::fabs(g.cells[i].x - x) < kSameCell && std::fabs(g.cells[i].y - y) < kSameCell) return static_cast<int>(i);
    return -1;
  };

  // The lattice k * spacing, centred on the tank axis (the start column of docs/model.md §1).
  const int k_max = static_cast<int>(std::floor(half / g.spacing + 1e-9));
  if ((2.0 * k_max + 1) * (2.0 * k_max + 1) > kMaxCells)
    throw ConfigError("grid: spacing " + num(g.spacing) + " gives more than " + std::to_string(kMaxCells) + " cells");
  for (int i = -k_max; i <= k_max; ++i)
    for (int j = -k_max; j <= k_max; ++j) {
      const double x = i * g.spacing, y = j * g.spacing;
      if (clear(x, y)) g.cells.push_back({x, y, GridCellSource::lattice, -1, RiserSide::none});
    }

  // Both sides of every riser as seen from the air pose (near: in front, far: in its shadow),
  // and its left and right, each at the clearance from the riser's surface.
  if (spec.riser_sides)
    for (std::size_t i = 0; i < s.risers.size(); ++i) {
      const Riser& r = s.risers[i];
      double ux = r.x - g.air[0], uy = r.y - g.air[1];
      const double n = std::hypot(ux, uy);
      if (n < kSameCell) ux = 1, uy = 0; else ux /= n, uy /= n;
      const double d = r.radius + g.clearance;
      const std::pair<RiserSide, std::array<double, 2>> sides[] = {
          {RiserSide::near, {r.x - d * ux, r.y - d * uy}},
          {RiserSide::far, {r.x + d * ux, r.y + d * uy}},
          {RiserSide::left, {r.x - d * uy, r.y + d * ux}},
          {RiserSide::right, {r.x + d * uy, r.y - d * ux}}};
      for (const auto& [side, p] : sides) {
        if (!clear(p[0], p[1])) {
          ++g.riser_sides_dropped;
          continue;
        }
        const int at = find(p[0], p[1]);
        if (at < 0) {
          g.cells.push_back({p[0], p[1], GridCellSource::riser_side, static_cast<int>(i), side});
        } else if (g.cells[at].riser < 0) {
          g.cells[at].riser = static_cast<int>(i);
          g.cells[at].side = side;
        }
      }
    }

  // The named tests' poses are cells too, so the Table II pairs are grid members.
  for (const ScenarioTest& t : s.tests)
    for (const Vec3d& p : {t.start, t.target}) {
      const bool water_end = !in_air(p) && p[2] == g.water[2];
      const bool air_end = g.vary == GridVary::target && in_air(p) && p[2] == g.air[2];
      if (!water_end && !air_end) continue;
      const int at = find(p[0], p[1]);
      if (at < 0) {
        g.cells.push_back({p[0], p[1], GridCellSource::test, -1, RiserSide::none});
      } else {  // a lattice cell rounded off the pose (20 * 0.1 != 2): take the pose's exact value
        g.cells[at].x = p[0];
        g.cells[at].y = p[1];
      }
    }

  for (GridDirection dir : spec.directions)
    for (std::size_t c = 0; c < g.cells.size(); ++c) {
      const GridCell& cell = g.cells[c];
      GridPair p;
      p.cell = static_cast<int>(c);
      p.direction = dir;
      if (dir == GridDirection::air_water) {
        p.start = g.air;
        p.target = {cell.x, cell.y, g.water[2]};
      } else if (g.vary == GridVary::water) {
        p.start = {cell.x, cell.y, g.water[2]};
        p.target = g.air;
      } else {
        p.start = g.water;
        p.target = {cell.x, cell.y, g.air[2]};
      }
      for (std::size_t t = 0; t < s.tests.size(); ++t)
        if (s.tests[t].start == p.start && s.tests[t].target == p.target) p.test = static_cast<int>(t);
      g.pairs.push_back(p);
    }
  return g;
}

std::string GridSummary::lines() const {
  std::string out;
  for (const auto& d : directions) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%-9s  solved %d/%d pairs (%.1f %%)  trial success %d/%d (%.1f %%)\n",
                  grid_direction_name(d.direction), d.solved, d.pairs, 100.0 * d.solved_fraction(), d.successes,
                  d.trials, 100.0 * d.success_fraction());
    out += buf;
  }
  if (interrupted) out += "[interrupted after " + std::to_string(pairs_completed) + "/" + std::to_string(pairs_requested) + " pairs]\n";
  return out;
}

GridSummary run_grid(const ExperimentConfig& cfg, const std::string& config_yaml, const Grid& grid,
                     const EvalOptions& opt, const Policy& policy, const std::atomic<bool>& stop) {
  const Scenario& s = cfg.scenario;
  const bool lee = !policy;
  GridSummary sum;
  sum.pairs_requested = static_cast<int>(grid.pairs.size());
  for (const GridPair& p : grid.pairs) {
    if (std::none_of(sum.directions.begin(), sum.directions.end(), [&](const auto& d) { return d.direction == p.direction; }))
      sum.directions.push_back({p.direction});
  }
  auto dir_sum = [&](GridDirection d) -> GridDirectionSummary& {
    return *std::find_if(sum.directions.begin(), sum.directions.end(), [&](const auto& x) { return x.direction == d; });
  };

  std::optional<io::H5Output> file;
  std::optional<io::TableOf<GridPairRow>> pairs_t;
  std::optional<io::TableOf<GridTrialRow>> trials_t;
  if (!opt.out.empty()) {
    file.emplace(io::H5Output::create(opt.out));
    write_run_attrs(*file, "grid", config_yaml, opt.seed, cfg);
    write_policy_attrs(*file, opt.checkpoint, lee, opt.policy_kind);
    file->set_attr("/", "trials_per_pair", grid.trials);
    file->set_attr("/", "pairs_requested", sum.pairs_requested);
    file->set_attr("/", "cells", static_cast<int>(grid.cells.size()));
    file->set_attr("/", "spacing", grid.spacing);
    file->set_attr("/", "clearance", grid.clearance);
    file->set_attr("/", "vary", std::string(grid.vary == GridVary::water ? "water" : "target"));
    file->set_attr("/", "air", std::vector<double>{grid.air[0], grid.air[1], grid.air[2]});
    file->set_attr("/", "water", std::vector<double>{grid.water[0], grid.water[1], grid.water[2]});
    file->set_attr("/", "riser_sides_dropped", grid.riser_sides_dropped);
    file->set_attr("/", "tank_half_width", s.tank_half_width);
    std::vector<double> risers;
    for (const Riser& r : s.risers) risers.insert(risers.end(), {r.x, r.y, r.radius});
    file->set_attr("/", "risers", risers);  // x, y, radius of each riser in turn
    std::string directions;
    for (const auto& d : sum.directions) {
      if (!directions.empty()) directions += ',';
      directions += grid_direction_name(d.direction);
    }
    file->set_attr("/", "directions", directions);
    std::string tests;
    for (std::size_t t = 0; t < s.tests.size(); ++t) {
      if (t) tests += ',';
      tests += s.tests[t].name;
    }
    file->set_attr("/", "tests", tests);  // the names that /pairs/test indexes
    pairs_t.emplace(*file, "/pairs");
    trials_t.emplace(*file, "/trials");
  }

  const auto t0 = std::chrono::steady_clock::now();
  int trials_done = 0;
  for (std::size_t pi = 0; pi < grid.pairs.size(); ++pi) {
    if (stop.load()) {
      sum.interrupted = true;
      break;
    }
    const GridPair& pair = grid.pairs[pi];
    // One pair is one Table II evaluation of its poses (docs/model.md §5.4), without a file of its own.
    EvalOptions o = opt;
    o.trials = grid.trials;
    o.out.clear();
    o.record_trajectories = false;
    o.start = Vector3(pair.start[0], pair.start[1], pair.start[2]);
    o.target = Vector3(pair.target[0], pair.target[1], pair.target[2]);
    // Per trial, so that the minima do not depend on the order the trials run in.
    std::vector<double> min_distance(grid.trials, std::numeric_limits<double>::infinity()), min_range = min_distance;
    o.on_step = [&](int i, const NavEnv& e, int, const Eigen::Vector3d&, double) {
      min_distance[i] = std::min(min_distance[i], e.distance_to_target());
      const Observation& ob = e.observation();
      for (int b = 0; b < kTrajectoryRanges; ++b) min_range[i] = std::min(min_range[i], static_cast<double>(ob[b]));
    };
    const auto on_trial = [&](int i, const TrialResult& r) {
      if (trials_t) {
        GridTrialRow row;
        static_cast<TrialColumns&>(row) = trial_columns(i, opt.seed + static_cast<std::uint64_t>(i), r);
        row.pair = static_cast<int>(pi);
        row.min_distance = min_distance[i];
        row.min_range = min_range[i];
        trials_t->append(row);
      }
    };
    const EvalSummary es = run_eval(cfg, config_yaml, o, policy, stop, on_trial);
    trials_done += es.trials;
    if (es.trials > 0) {
      const int successes = static_cast<int>(std::lround(es.success_pct * es.trials / 100.0));
      const bool solved = successes == grid.trials;
      if (es.trials == grid.trials) {  // a pair cut short is in the file but not in the fractions
        GridDirectionSummary& d = dir_sum(pair.direction);
        ++d.pairs;
        d.solved += solved;
        d.trials += es.trials;
        d.successes += successes;
        ++sum.pairs_completed;
      }
      if (pairs_t) {
        const GridCell& cell = grid.cells[pair.cell];
        GridPairRow row;
        row.pair = static_cast<int>(pi);
        row.direction = static_cast<int>(pair.direction);
        row.cell = {cell.x, cell.y};
        row.start = pair.start;
        row.target = pair.target;
        row.start_medium = in_air(pair.start) ? 0 : 1;
        row.target_medium = in_air(pair.target) ? 0 : 1;
        row.source = static_cast<int>(cell.source);
        row.riser = cell.riser;
        row.riser_side = static_cast<int>(cell.side);
        row.test = pair.test;
        row.trials = es.trials;
        row.successes = successes;
        row.success_fraction = static_cast<double>(successes) / es.trials;
        row.solved = solved;
        pairs_t->append(row);
      }
    }
    if (es.interrupted) {
      sum.interrupted = true;
      break;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (file) {
    file->set_attr("/", "pairs_completed", sum.pairs_completed);
    file->set_attr("/", "trials_completed", trials_done);
    for (const auto& d : sum.directions) {
      const std::string n = grid_direction_name(d.direction);
      file->set_attr("/", "pairs_" + n, d.pairs);
      file->set_attr("/", "solved_" + n, d.solved);
      file->set_attr("/", "solved_fraction_" + n, d.solved_fraction());
      file->set_attr("/", "success_fraction_" + n, d.success_fraction());
    }
    file->set_attr("/", "wall_time_s", wall);  // provenance only, not reproducible
    file->commit(!sum.interrupted);  // sets `complete` last
  }
  return sum;
}

}  // namespace huauv
