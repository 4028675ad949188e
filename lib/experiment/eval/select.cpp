#include "experiment/eval/select.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "common/rng_streams.hpp"
#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/eval/eval.hpp"
#include "experiment/policy/policy_file.hpp"
#include "io/atomic_file.hpp"

namespace huauv {

namespace fs = std::filesystem;

std::vector<ValidationPair> validation_pairs(const ExperimentConfig& cfg_in, const ValidationSpec& spec) {
  ExperimentConfig cfg = cfg_in;
  cfg.task.start_sampling = StartSampling::tank;  // the sampler's geometry, whatever the run trained on
  cfg.task.tank_edge_fraction = spec.edge_fraction;  // the spec's, whatever the run trained on
  cfg.task.tank_edge_band = TaskParams{}.tank_edge_band;
  const NavEnv env(cfg);
  Rng rng(Rng::derive(spec.seed, rng_stream::kValidation));
  std::vector<Vector3> named;
  for (const ScenarioTest& t : cfg.scenario.tests)
    for (const Vec3d& p : {t.start, t.target}) named.emplace_back(p[0], p[1], p[2]);
  const auto near_named = [&](const Vector3& p) {
    return std::any_of(named.begin(), named.end(), [&](const Vector3& q) { return (p - q).norm() < spec.exclusion; });
  };
  std::vector<ValidationPair> pairs;
  for (const bool air_water : {true, false}) {
    for (int i = 0; i < spec.pairs_per_direction; ++i) {
      for (int attempt = 0;; ++attempt) {
        if (attempt == 1000) throw std::runtime_error("validation pairs: no pair clear of the named tests' poses");
        const Vector3 air = env.sample_tank_point(false, {}, 0.0, rng);
        const Vector3 water = env.sample_tank_point(true, {air}, cfg.task.goal_clear_previous, rng);
        if (near_named(air) || near_named(water)) continue;
        pairs.push_back(air_water ? ValidationPair{air, water, true} : ValidationPair{water, air, false});
        break;
      }
    }
  }
  return pairs;
}

namespace {

std::string csv(const SelectionResult& r) {
  std::ostringstream o;
  o << "episode,checkpoint,solved_air_water,solved_water_air,pairs,score,selected\n";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const SelectionRow& s = r.rows[i];
    o << s.episode << ',' << s.checkpoint << ',' << s.solved_air_water << ',' << s.solved_water_air << ',' << s.pairs
      << ',' << std::setprecision(6) << s.score() << ',' << (static_cast<int>(i) == r.best ? 1 : 0) << '\n';
  }
  return o.str();
}

}  // namespace

SelectionResult run_selection(const std::string& run_dir, const ValidationSpec& spec, const std::atomic<bool>& stop,
                              std::ostream& out) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir)) throw UsageError(run_dir + ": not a run directory");
  // Kept checkpoints, then the final one (its episode from the policy's provenance).
  std::vector<std::string> files;
  if (fs::is_directory(dir / "checkpoints"))
    for (const auto& e : fs::directory_iterator(dir / "checkpoints"))
      if (std::regex_match(e.path().filename().string(), std::regex(R"(ep\d{5}\.bin)")))
        files.push_back((fs::path("checkpoints") / e.path().filename()).string());
  std::sort(files.begin(), files.end());
  if (fs::exists(dir / "checkpoint.bin")) files.push_back("checkpoint.bin");
  if (files.empty())
    throw UsageError(run_dir + ": no checkpoint.bin or checkpoints/epNNNNN.bin to choose from (a `huauv train --out` "
                     "directory; keep checkpoints with train.keep_checkpoints_every)");

  SelectionResult result;
  std::vector<ValidationPair> pairs;
  std::string config_yaml;
  std::optional<ExperimentConfig> cfg;  // the run's, the same for every checkpoint (checked below)
  for (const std::string& f : files) {
    if (stop.load()) throw std::runtime_error("select: interrupted; " + run_dir + " left as it was");
    PolicyFile pf = policy_from_checkpoint((dir / f).string());
    if (pairs.empty()) {
      config_yaml = pf.config_yaml;
      cfg = parse_stored_config(pf.config_yaml, (dir / "config.yaml").string());
      pairs = validation_pairs(*cfg, spec);
    } else if (pf.config_yaml != config_yaml) {
      throw std::runtime_error(run_dir + ": " + f + " was trained with another config than the run's other checkpoints");
    }
    SelectionRow row;
    row.episode = pf.provenance.episodes;
    row.checkpoint = f;
    if (f == "checkpoint.bin" && !result.rows.empty() && result.rows.back().episode == row.episode) continue;  // kept copy
    NavEnv env(*cfg);
    const Policy policy = [&pf](const Observation& o) {
      float act[kActDim];
      pf.policy.act(o.data(), act);
      return Eigen::Vector3d(act[0], act[1], act[2]);
    };
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const TrialResult r = run_trial(env, pairs[i].start, 0.0, pairs[i].target, spec.seed + i, policy);
      (pairs[i].air_water ? row.solved_air_water : row.solved_water_air) += r.success;
    }
    row.pairs = static_cast<int>(pairs.size());
    out << "select: " << run_dir << "/" << f << " (episode " << row.episode << "): " << row.solved_air_water << " + "
        << row.solved_water_air << " of " << row.pairs << " validation pairs\n";
    result.rows.push_back(row);
  }
  for (std::size_t i = 0; i < result.rows.size(); ++i)
    if (result.best < 0 || result.rows[i].score() >= result.rows[static_cast<std::size_t>(result.best)].score())
      result.best = static_cast<int>(i);
  const SelectionRow& b = result.rows[static_cast<std::size_t>(result.best)];
  io::copy_file_atomic((dir / b.checkpoint).string(), (dir / "selected.bin").string());
  io::write_file_atomic((dir / "selection.csv").string(), csv(result));
  std::ostringstream vp;
  vp << "pair,direction,start_x,start_y,start_z,target_x,target_y,target_z,trial_seed\n" << std::setprecision(17);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const ValidationPair& q = pairs[i];
    vp << i << ',' << (q.air_water ? "air_water" : "water_air") << ',' << q.start.x() << ',' << q.start.y() << ','
       << q.start.z() << ',' << q.target.x() << ',' << q.target.y() << ',' << q.target.z() << ',' << spec.seed + i << '\n';
  }
  io::write_file_atomic((dir / "validation_pairs.csv").string(), vp.str());
  std::ostringstream y;
  y << "# huauv select: the checkpoint chosen on validation pairs (docs/navigator.md)\n"
    << "selected: " << b.checkpoint << "\nepisode: " << b.episode << "\nscore: " << std::setprecision(6) << b.score()
    << "\nsolved_air_water: " << b.solved_air_water << "\nsolved_water_air: " << b.solved_water_air
    << "\npairs_per_direction: " << spec.pairs_per_direction << "\nvalidation_seed: " << spec.seed
    << "\nexclusion: " << spec.exclusion << "\ncheckpoints: " << result.rows.size() << "\n";
  if (spec.edge_fraction > 0.0) y << "edge_fraction: " << spec.edge_fraction << "\n";
  io::write_file_atomic((dir / "selection.yaml").string(), y.str());
  out << "select: " << run_dir << ": picked " << b.checkpoint << " (episode " << b.episode << "), "
      << (b.solved_air_water + b.solved_water_air) << " of " << b.pairs << " validation pairs -> "
      << (dir / "selected.bin").string() << "\n";
  return result;
}

}  // namespace huauv
