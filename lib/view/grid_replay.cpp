#include "view/grid_replay.hpp"

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/eval/eval.hpp"
#include "experiment/policy/policy_file.hpp"

namespace fs = std::filesystem;

namespace huauv::view {

namespace {

struct NoReplay {
  std::string why;
};

// A policy file starts with HUAUVPOL (docs/policy_format.md), a checkpoint with HUAUVCKP.
bool is_policy_file(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::memcmp(magic, "HUAUVPOL", 8) == 0;
}

void append(TrajectoryColumns& c, std::int64_t trial, const TrajectoryRow& row) {
  c.trial.push_back(trial);
  c.step.push_back(row.step);
  c.time.push_back(row.time);
  c.position.insert(c.position.end(), row.position.begin(), row.position.end());
  c.orientation.insert(c.orientation.end(), row.orientation.begin(), row.orientation.end());
  c.ranges.insert(c.ranges.end(), row.ranges.begin(), row.ranges.end());
  c.medium.push_back(row.medium);
  c.distance.push_back(row.distance);
  c.reward.push_back(row.reward);
  c.linear_velocity.insert(c.linear_velocity.end(), row.linear_velocity.begin(), row.linear_velocity.end());
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

GridReplay fly(const std::string& path, const io::H5Reader& r) {
  auto attr = [&](const char* a) {
    if (!r.has_attr("/", a)) throw NoReplay{std::string("the file lacks the attribute '") + a + "'"};
    return r.get_attr_string("/", a);
  };
  const std::string yaml = attr("config"), method = attr("method"), policy_kind = attr("policy");
  const std::string source = r.has_attr("/", "checkpoint") ? r.get_attr_string("/", "checkpoint") : "";
  if (!r.has_attr("/", "seed")) throw NoReplay{"the file lacks the attribute 'seed'"};
  const auto seed = static_cast<std::uint64_t>(r.get_attr_int("/", "seed"));
  ExperimentConfig cfg;
  try {
    cfg = parse_stored_config(yaml, path + ": config attribute");
  } catch (const std::exception& e) {
    throw NoReplay{std::string("its config does not parse: ") + e.what()};
  }
  if (method != method_name(cfg.method)) throw NoReplay{"its method attribute '" + method + "' is not its config's"};
  if (policy_kind == "continued_training") throw NoReplay{"a continued-training grid depends on the order of its pairs"};

  // The policy source as `huauv eval` was given it: relative to where it ran, so tried as
  // written and then beside the grid file.
  std::string checkpoint, policy_file;
  if (!source.empty()) {
    std::string p = source;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      const fs::path beside = fs::path(path).parent_path() / source;
      if (fs::path(source).is_relative() && fs::is_regular_file(beside, ec))
        p = beside.string();
      else
        throw NoReplay{"its policy source " + source + " (the checkpoint attribute) is not found"};
    }
    (is_policy_file(p) ? policy_file : checkpoint) = p;
  } else if (cfg.method != Method::lee) {
    throw NoReplay{std::string("method ") + method + " and no checkpoint attribute"};
  }
  std::unique_ptr<EvalPolicy> ep;
  try {
    ep = make_eval_policy(cfg, path + ": config attribute", checkpoint, policy_file, seed);
  } catch (const std::exception& e) {
    throw NoReplay{std::string("its policy does not load: ") + e.what()};
  }
  if (ep->continued) throw NoReplay{"a continued-training grid depends on the order of its pairs"};
  const bool lee = !ep->policy;
  if ((lee ? "lee" : policy_kind_name(ep->opt.policy_kind)) != policy_kind)
    throw NoReplay{"its policy attribute '" + policy_kind + "' is not what its config and policy source give"};

  const auto pair_id = r.read_i64("/pairs/pair");
  const auto start = r.read_f64_2d("/pairs/start").data, target = r.read_f64_2d("/pairs/target").data;
  const auto t_pair = r.read_i64("/trials/pair"), t_trial = r.read_i64("/trials/trial");
  const auto t_outcome = r.read_i64("/trials/outcome"), t_cause = r.read_i64("/trials/collision_cause");
  const auto t_steps = r.read_i64("/trials/steps");
  const auto t_air = r.read_f64("/trials/t_air"), t_under = r.read_f64("/trials/t_under");
  const auto t_final = r.read_f64("/trials/final_distance");
  if (start.size() != 3 * pair_id.size() || target.size() != 3 * pair_id.size()) throw NoReplay{"/pairs is damaged"};

  GridReplay g;
  const auto t0 = std::chrono::steady_clock::now();
  const std::atomic<bool> stop{false};
  std::size_t k0 = 0;  // the first /trials row of the pair: the file keeps them pair by pair
  for (std::size_t p = 0; p < pair_id.size(); ++p) {
    std::vector<std::int64_t> rows;
    for (std::size_t k = k0; k < t_pair.size() && t_pair[k] == pair_id[p]; ++k) {
      if (t_trial[k] != static_cast<std::int64_t>(rows.size()))
        throw NoReplay{"/trials row " + std::to_string(k) + " is not trial " + std::to_string(rows.size()) +
                       " of pair " + std::to_string(pair_id[p])};
      rows.push_back(static_cast<std::int64_t>(k));
    }
    k0 += rows.size();
    if (rows.empty()) continue;
    EvalOptions o = ep->opt;
    o.trials = static_cast<int>(rows.size());
    o.seed = seed;
    o.out.clear();
    o.record_trajectories = false;
    o.start = Vector3(start[3 * p], start[3 * p + 1], start[3 * p + 2]);
    o.target = Vector3(target[3 * p], target[3 * p + 1], target[3 * p + 2]);
    o.on_step = [&](int i, const NavEnv& e, int step, const Eigen::Vector3d& a, double rew) {
      append(g.flights, rows[i], trajectory_row(i, step, e, a, rew, lee));
    };
    std::string mismatch;
    const auto on_trial = [&](int i, const TrialResult& t) {
      const std::size_t k = static_cast<std::size_t>(rows[i]);
      if (!mismatch.empty()) return;
      if (static_cast<int>(t.outcome) != t_outcome[k] || static_cast<int>(t.cause) != t_cause[k] ||
          t.steps != t_steps[k] || t.t_air != t_air[k] || t.t_under != t_under[k] || t.final_distance != t_final[k])
        mismatch = "pair " + std::to_string(pair_id[p]) + " trial " + std::to_string(i) + " flown again: outcome " +
                   std::to_string(static_cast<int>(t.outcome)) + ", " + std::to_string(t.steps) +
                   " steps, final distance " + num(t.final_distance) + "; the file's: outcome " +
                   std::to_string(t_outcome[k]) + ", " + std::to_string(t_steps[k]) + " steps, final distance " +
                   num(t_final[k]) + " (another huauv build, or a changed policy source?)";
    };
    run_eval(cfg, yaml, o, ep->policy, stop, on_trial);
    if (!mismatch.empty()) throw NoReplay{mismatch};
    g.trials += static_cast<std::int64_t>(rows.size());
  }
  if (k0 != t_pair.size()) throw NoReplay{"/trials row " + std::to_string(k0) + " belongs to no pair in order"};
  g.flights.beams = kTrajectoryRanges;
  g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  g.ok = true;
  return g;
}

}  // namespace

GridReplay replay_grid(const std::string& path, const io::H5Reader& r) {
  try {
    return fly(path, r);
  } catch (const NoReplay& e) {
    GridReplay g;
    g.why = e.why;
    return g;
  } catch (const std::exception& e) {
    GridReplay g;
    g.why = std::string("flying it again failed: ") + e.what();
    return g;
  }
}

}  // namespace huauv::view
