// huauv select (experiment/eval/select.hpp): the validation pairs keep the sampler's clearances and
// stay clear of the named tests' poses; every checkpoint's score equals `huauv eval` of its
// pairs one by one; the pick is the best (the later on a tie), copied bit for bit; bad input
// exits 2.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.hpp"
#include "config/config.hpp"
#include "experiment/eval/select.hpp"

using namespace huauv;
using huauv::test::run_huauv;
namespace fs = std::filesystem;

namespace {
std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}
std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST(Select, ValidationPairsKeepClearAndAreFixed) {
  const ExperimentConfig cfg = parse_config("scenario: env2\nmethod: sac\n", "v.yaml");
  ValidationSpec spec;
  const auto pairs = validation_pairs(cfg, spec);
  ASSERT_EQ(pairs.size(), 100u);
  const double clear = cfg.task.tank_clearance, half = cfg.scenario.tank_half_width;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const ValidationPair& p = pairs[i];
    EXPECT_EQ(p.air_water, i < 50);
    const Vector3 air = p.air_water ? p.start : p.target, water = p.air_water ? p.target : p.start;
    EXPECT_GT(air.z(), 0.0);
    EXPECT_LT(water.z(), 0.0);
    for (const Vector3& q : {air, water}) {
      EXPECT_LE(std::fabs(q.x()), half - clear);
      EXPECT_LE(std::fabs(q.y()), half - clear);
      for (const Riser& r : cfg.scenario.risers) EXPECT_GE(std::hypot(q.x() - r.x, q.y() - r.y), r.radius + clear);
      for (const ScenarioTest& t : cfg.scenario.tests)  // Table II's poses, and the map's air pose
        for (const Vec3d& n : {t.start, t.target}) EXPECT_GE((q - Vector3(n[0], n[1], n[2])).norm(), spec.exclusion);
    }
  }
  const auto again = validation_pairs(cfg, spec);
  for (std::size_t i = 0; i < pairs.size(); ++i) EXPECT_EQ(pairs[i].start, again[i].start);
  spec.seed = 778;
  EXPECT_NE(validation_pairs(cfg, spec)[0].start, pairs[0].start);
}

TEST(Select, ScoresEqualEvalAndPicksTheBest) {
  const fs::path run = huauv::test::tmp_path("huauv_select_", "run");
  fs::remove_all(run);
  const fs::path cfg = huauv::test::tmp_path("huauv_select_", "c.yaml");
  {
    std::ofstream(cfg) << "scenario: env1\nmethod: ddpg\n"
                          "agent: {actor_hidden: [16], critic_hidden: [16], batch_size: 16, warmup: 32}\n"
                          "task: {max_steps: 60, start_sampling: tank, arrival_radius: 5.0}\n"
                          "train: {eval_every: 0, keep_checkpoints_every: 2}\n";
  }
  ASSERT_EQ(run_huauv("train " + cfg.string() + " --episodes 6 --seed 3 --out " + run.string()).rc, 0);
  const auto r = run_huauv("select " + run.string() + " --pairs 3 --seed 41");
  ASSERT_EQ(r.rc, 0) << r.out;
  // ep00002, ep00004, ep00006; checkpoint.bin is the same episode as ep00006 and is not repeated.
  const auto rows = read_csv(run / "selection.csv");
  ASSERT_EQ(rows.size(), 3u);
  const auto pairs = read_csv(run / "validation_pairs.csv");
  ASSERT_EQ(pairs.size(), 6u);
  int best = -1, successes = 0;
  double best_score = -1;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    // Each pair flown by `huauv eval` on its own: one trial, seed = the pair's trial seed.
    int solved[2] = {0, 0};
    for (const auto& p : pairs) {
      const fs::path h5 = run / "pair.h5";
      fs::remove(h5);
      const auto e = run_huauv("eval " + (run / "config.yaml").string() + " --checkpoint " + (run / rows[k][1]).string() +
                               " --start " + p[2] + "," + p[3] + "," + p[4] + " --target " + p[5] + "," + p[6] + "," + p[7] +
                               " --trials 1 --seed " + p[8] + " --out " + h5.string());
      ASSERT_EQ(e.rc, 0) << e.out;
      solved[p[1] == "water_air"] += e.out.find("success 100") != std::string::npos;
      ASSERT_TRUE(e.out.find("success 100") != std::string::npos || e.out.find("success 0") != std::string::npos) << e.out;
    }
    successes += solved[0] + solved[1];
    EXPECT_EQ(std::stoi(rows[k][2]), solved[0]) << rows[k][1];
    EXPECT_EQ(std::stoi(rows[k][3]), solved[1]) << rows[k][1];
    const double score = std::stod(rows[k][5]);
    if (score >= best_score) best_score = score, best = static_cast<int>(k);
  }
  // The test's 5 m radius gives some arrivals, so the comparison with eval is not of zeros only.
  EXPECT_GT(successes, 0);
  EXPECT_LT(successes, 18);
  for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(rows[k][6], static_cast<int>(k) == best ? "1" : "0");
  EXPECT_EQ(bytes(run / "selected.bin"), bytes(run / rows[static_cast<std::size_t>(best)][1]));
  std::ifstream y(run / "selection.yaml");
  std::stringstream ys;
  ys << y.rdbuf();
  EXPECT_NE(ys.str().find("selected: " + rows[static_cast<std::size_t>(best)][1]), std::string::npos);
  fs::remove_all(run);
}

TEST(Select, BadInputExitsTwo) {
  auto r = run_huauv("select /nonexistent/run");
  EXPECT_EQ(r.rc, 2) << r.out;
  const fs::path empty = huauv::test::tmp_path("huauv_select_", "empty");
  fs::create_directories(empty);
  r = run_huauv("select " + empty.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find(empty.string()), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(empty / "selected.bin"));
  r = run_huauv("select " + empty.string() + " --pairs 0");
  EXPECT_EQ(r.rc, 2) << r.out;
}
