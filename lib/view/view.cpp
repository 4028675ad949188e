// huauv view: the files' data as the page's JSON header, and the page (docs/viewer.md).
#include "view/view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <set>

#include "config/config.hpp"
#include "experiment/commands.hpp"
#include "experiment/version.hpp"
#include "io/atomic_file.hpp"
#include "io/h5_output.hpp"
#include "view/grid_replay.hpp"
#include "view/viewer_bundle.hpp"

namespace fs = std::filesystem;

namespace huauv::view {

std::string base64(const void* data, std::size_t n) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string s;
  s.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    s += k[v >> 18];
    s += k[(v >> 12) & 63];
    s += k[(v >> 6) & 63];
    s += k[v & 63];
  }
  if (i < n) {
    const unsigned v = (p[i] << 16) | (i + 1 < n ? p[i + 1] << 8 : 0);
    s += k[v >> 18];
    s += k[(v >> 12) & 63];
    s += i + 1 < n ? k[(v >> 6) & 63] : '=';
    s += '=';
  }
  return s;
}

namespace {

// A minimal JSON writer: the page's header is small apart from its base64 strings.
struct Json {
  std::string s;
  bool first = true;
  void sep() {
    if (!first) s += ',';
    first = false;
  }
  void key(const std::string& k) {
    sep();
    str_raw(k);
    s += ':';
    first = true;  // the value follows without a comma
  }
  void str_raw(const std::string& v) {
    s += '"';
    for (const char c : v) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        s += '\\';
        s += c;
      } else if (u < 0x20 || c == '<' || c == '>' || c == '&') {
        // < escaped so that no "</script" can close the page's data element.
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", u);
        s += buf;
      } else {
        s += c;
      }
    }
    s += '"';
  }
  void str(const std::string& v) {
    sep();
    str_raw(v);
  }
  void num(double v) {
    sep();
    if (!std::isfinite(v)) {
      s += "null";
      return;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    s += buf;
  }
  void integer(std::int64_t v) {
    sep();
    s += std::to_string(v);
  }
  void raw(const std::string& v) {
    sep();
    s += v;
  }
  void begin(char c) {
    sep();
    s += c;
    first = true;
  }
  void end(char c) {
    s += c;
    first = false;
  }
  void nums(const std::vector<double>& v) {
    begin('[');
    for (double x : v) num(x);
    end(']');
  }
};

enum class Col { f64, f32, i32, u8 };

// One column as {t, w, n, b}: the values converted to `type`, little endian, base64.
template <class Src>
std::string column(const std::vector<Src>& v, int width, Col type) {
  const std::int64_t n = width ? static_cast<std::int64_t>(v.size()) / width : 0;
  std::string bytes;
  auto put = [&](auto x) {
    const char* p = reinterpret_cast<const char*>(&x);
    bytes.append(p, sizeof x);
  };
  const char* t = "f64";
  switch (type) {
    case Col::f64: bytes.reserve(v.size() * 8); for (auto x : v) put(static_cast<double>(x)); t = "f64"; break;
    case Col::f32: bytes.reserve(v.size() * 4); for (auto x : v) put(static_cast<float>(x)); t = "f32"; break;
    case Col::i32: bytes.reserve(v.size() * 4); for (auto x : v) put(static_cast<std::int32_t>(x)); t = "i32"; break;
    case Col::u8: bytes.reserve(v.size()); for (auto x : v) put(static_cast<std::uint8_t>(x)); t = "u8"; break;
  }
  return std::string("{\"t\":\"") + t + "\",\"w\":" + std::to_string(width) + ",\"n\":" + std::to_string(n) +
         ",\"b\":\"" + base64(bytes.data(), bytes.size()) + "\"}";
}

// A huauv file opened for the page: every read failure becomes a UsageError naming the file.
struct File {
  std::string path;
  io::H5Reader r;

  explicit File(const std::string& p) : path(p), r(open(p)) {}
  static io::H5Reader open(const std::string& p) {
    std::error_code ec;
    if (!fs::exists(p, ec)) throw UsageError(p + ": no such file");
    try {
      return io::H5Reader(p);
    } catch (const io::IoError&) {
      throw UsageError(p + ": not a readable HDF5 file (not a huauv file, or truncated)");
    }
  }
  [[noreturn]] void bad(const std::string& what) const { throw UsageError(path + ": " + what); }

  std::string attr_s(const std::string& name) const {
    if (!r.has_attr("/", name)) bad("not a huauv file of this kind: lacks the root attribute '" + name + "'");
    return r.get_attr_string("/", name);
  }
  std::int64_t attr_i(const std::string& name, std::int64_t dflt) const {
    return r.has_attr("/", name) ? r.get_attr_int("/", name) : dflt;
  }
  std::vector<double> attr_v(const std::string& name) const {
    return r.has_attr("/", name) ? r.get_attr_doubles("/", name) : std::vector<double>{};
  }
  // The dataset, checked to exist with `rows` rows (-1: any) and `width`.
  void need(const std::string& ds, std::int64_t rows, int width) const {
    if (!r.exists(ds)) bad("lacks the dataset " + ds + " that huauv view needs");
    if (width > 0 && r.width(ds) != width)
      bad(ds + " has width " + std::to_string(r.width(ds)) + ", expected " + std::to_string(width));
    if (rows >= 0 && r.rows(ds) != rows)
      bad(ds + " has " + std::to_string(r.rows(ds)) + " rows, its table " + std::to_string(rows) +
          " (truncated?)");
  }
  std::vector<double> f64(const std::string& ds) const { return r.read_f64_2d(ds).data; }
  std::vector<std::int64_t> i64(const std::string& ds) const { return r.read_i64_2d(ds).data; }
};

// The columns of `table` named in `cols` (name, type, width), all with the first one's rows.
std::int64_t table_json(Json& j, const File& f, const std::string& table,
                        const std::vector<std::tuple<std::string, Col, int>>& cols) {
  const std::string first = table + "/" + std::get<0>(cols.front());
  f.need(first, -1, 0);
  const std::int64_t rows = f.r.rows(first);
  for (const auto& [name, type, width] : cols) {
    const std::string ds = table + "/" + name;
    f.need(ds, rows, width);
    j.key(name);
    if (type == Col::f64 || type == Col::f32)
      j.raw(column(f.f64(ds), width, type));
    else
      j.raw(column(f.i64(ds), width, type));
  }
  return rows;
}

void vec3(Json& j, const std::string& k, const Vec3d& v) {
  j.key(k);
  j.nums({v[0], v[1], v[2]});
}

// The tank, risers, water surface, sensor and vehicle of the file's own config.
ExperimentConfig scene_json(Json& j, const File& f) {
  const std::string yaml = f.attr_s("config");
  ExperimentConfig cfg;
  try {
    cfg = parse_stored_config(yaml, f.path + ": config attribute");
  } catch (const std::exception& e) {
    f.bad(std::string("its config attribute does not parse: ") + e.what());
  }
  const auto& s = cfg.scenario;
  j.key("config");
  j.str(yaml);
  j.key("scene");
  j.begin('{');
  j.key("tank_half_width"); j.num(s.tank_half_width);
  j.key("wall_thickness"); j.num(s.wall_thickness);
  j.key("wall_z_min"); j.num(s.wall_z_min);
  j.key("wall_z_max"); j.num(s.wall_z_max);
  j.key("floor_z"); j.num(s.floor_z);
  j.key("ceiling_z"); j.num(s.ceiling_z);
  j.key("risers");
  j.begin('[');
  for (const auto& r : s.risers) j.nums({r.x, r.y, r.radius, r.z_min, r.z_max});
  j.end(']');
  vec3(j, "start", s.start);
  vec3(j, "target", s.target);
  j.key("start_yaw"); j.num(s.start_yaw);
  j.key("test"); j.str(s.test);
  const auto& w = cfg.medium.waves;
  j.key("waves");
  j.begin('{');
  j.key("amplitude"); j.num(w.amplitude);
  j.key("period"); j.num(w.period);
  j.key("direction"); j.num(w.direction);
  j.key("gravity"); j.num(cfg.sim.gravity);
  j.end('}');
  const auto& se = cfg.sensor;
  j.key("sensor");
  j.begin('{');
  j.key("beams"); j.integer(se.beams);
  j.key("fov_min_deg"); j.num(se.fov_min_deg);
  j.key("fov_max_deg"); j.num(se.fov_max_deg);
  j.key("mount_height"); j.num(se.mount_height);
  j.key("range_min"); j.num(se.range_min);
  j.key("range_max"); j.num(se.range_max);
  j.key("range_max_water"); j.num(se.range_max_water);
  j.key("no_return"); j.num(se.no_return);
  j.end('}');
  j.key("rotors");
  j.begin('[');
  for (const auto& r : cfg.vehicle.rotors) j.nums({r.position[0], r.position[1], r.position[2], double(r.direction)});
  j.end(']');
  vec3(j, "collision_box", cfg.vehicle.collision_box);
  j.key("arrival_radius"); j.num(cfg.task.arrival_radius);
  j.key("collision_range"); j.num(cfg.task.collision_range);
  j.key("step_duration"); j.num(cfg.task.step_duration);
  j.key("max_steps"); j.integer(cfg.task.max_steps);
  j.end('}');
  return cfg;
}

void common_attrs(Json& j, const File& f, const std::string& kind) {
  j.key("path"); j.str(f.path);
  j.key("name"); j.str(fs::path(f.path).filename().string());
  j.key("kind"); j.str(kind);
  j.key("complete"); j.integer(f.attr_i("complete", 0));
  for (const char* a : {"method", "scenario", "policy", "checkpoint", "version", "git_commit"}) {
    j.key(a);
    j.str(f.r.has_attr("/", a) ? f.r.get_attr_string("/", a) : "");
  }
  j.key("seed"); j.integer(f.attr_i("seed", 0));
}

// /trajectory of an eval file as columns, checked.
TrajectoryColumns read_trajectory(const File& f) {
  const std::string t = "/trajectory";
  f.need(t + "/trial", -1, 1);
  const std::int64_t n = f.r.rows(t + "/trial");
  const std::vector<std::tuple<std::string, int>> need = {
      {"step", 1}, {"time", 1}, {"position", 3}, {"orientation", 4}, {"ranges", 0}, {"medium", 1}, {"distance", 1}};
  for (const auto& [c, w] : need) f.need(t + "/" + c, n, w);
  TrajectoryColumns c;
  c.trial = f.i64(t + "/trial");
  c.step = f.i64(t + "/step");
  c.time = f.f64(t + "/time");
  c.position = f.f64(t + "/position");
  c.orientation = f.f64(t + "/orientation");
  c.beams = f.r.width(t + "/ranges");
  c.ranges = f.f64(t + "/ranges");
  c.medium = f.f64(t + "/medium");
  c.distance = f.f64(t + "/distance");
  for (const auto& [name, w, col] : {std::tuple{"reward", 1, &c.reward}, std::tuple{"linear_velocity", 3, &c.linear_velocity}}) {
    if (!f.r.exists(t + "/" + name)) continue;
    f.need(t + "/" + name, n, w);
    *col = f.f64(t + "/" + name);
  }
  return c;
}

// Trajectory columns, every `stride`-th step of each trial and its last. `what` names them in
// errors (the file's /trajectory, or a grid's flights).
void trajectory_json(Json& j, const File& f, const TrajectoryColumns& c, std::int64_t stride, FileSummary& sum) {
  const std::int64_t n = c.rows();
  const auto& trial = c.trial;
  const auto& step = c.step;
  std::vector<std::int64_t> keep;  // rows kept
  keep.reserve(static_cast<std::size_t>(n / stride + 1));
  // Runs of one trial: [trial, first kept row, kept rows]
  std::vector<std::array<std::int64_t, 3>> runs;
  for (std::int64_t i = 0; i < n; ++i) {
    const bool new_trial = i == 0 || trial[i] != trial[i - 1];
    const bool last = i + 1 == n || trial[i + 1] != trial[i];
    if (new_trial) {
      if (i > 0 && trial[i] < trial[i - 1]) f.bad("/trajectory/trial is not in trial order at row " + std::to_string(i));
      runs.push_back({trial[i], static_cast<std::int64_t>(keep.size()), 0});
    }
    if (new_trial || last || step[i] % stride == 0) {
      keep.push_back(i);
      ++runs.back()[2];
    }
  }
  auto pick = [&](const std::vector<double>& v, int w) {
    std::vector<double> out(keep.size() * w);
    for (std::size_t k = 0; k < keep.size(); ++k)
      std::copy_n(v.begin() + keep[k] * w, w, out.begin() + static_cast<std::ptrdiff_t>(k * w));
    return out;
  };
  j.begin('{');
  j.key("stride"); j.integer(stride);
  j.key("rows_in_file"); j.integer(n);
  j.key("rows"); j.integer(static_cast<std::int64_t>(keep.size()));
  j.key("runs");
  j.begin('[');
  for (const auto& r : runs) {
    j.begin('[');
    for (auto x : r) j.integer(x);
    j.end(']');
  }
  j.end(']');
  std::vector<double> steps_d(step.begin(), step.end());
  j.key("step"); j.raw(column(pick(steps_d, 1), 1, Col::i32));
  j.key("time"); j.raw(column(pick(c.time, 1), 1, Col::f32));
  j.key("position"); j.raw(column(pick(c.position, 3), 3, Col::f32));
  j.key("orientation"); j.raw(column(pick(c.orientation, 4), 4, Col::f32));
  j.key("ranges"); j.raw(column(pick(c.ranges, c.beams), c.beams, Col::f32));
  j.key("medium"); j.raw(column(pick(c.medium, 1), 1, Col::u8));
  j.key("distance"); j.raw(column(pick(c.distance, 1), 1, Col::f32));
  if (!c.reward.empty()) { j.key("reward"); j.raw(column(pick(c.reward, 1), 1, Col::f32)); }
  if (!c.linear_velocity.empty()) { j.key("linear_velocity"); j.raw(column(pick(c.linear_velocity, 3), 3, Col::f32)); }
  j.end('}');
  sum.trajectories = true;
  sum.rows = n;
  sum.rows_embedded = static_cast<std::int64_t>(keep.size());
  sum.stride = stride;
}

const std::vector<std::tuple<std::string, Col, int>> kTrialCols = {
    {"trial", Col::i32, 1},    {"success", Col::u8, 1},  {"outcome", Col::i32, 1},
    {"collision_cause", Col::i32, 1}, {"t_air", Col::f64, 1}, {"t_under", Col::f64, 1},
    {"steps", Col::i32, 1},    {"final_distance", Col::f64, 1}};

void eval_json(Json& j, const File& f, std::int64_t stride, FileSummary& sum) {
  j.key("trials_requested"); j.integer(f.attr_i("trials_requested", -1));
  j.key("eval");
  j.begin('{');
  sum.trials = table_json(j, f, "/eval", kTrialCols);
  j.end('}');
  if (f.r.exists("/trajectory")) {
    j.key("trajectory");
    trajectory_json(j, f, read_trajectory(f), stride, sum);
  } else {
    j.key("trajectory"); j.raw("null");
  }
}

void grid_json(Json& j, const File& f, const GridReplay* replay, std::int64_t stride, FileSummary& sum) {
  j.key("grid");
  j.begin('{');
  j.key("trials_per_pair"); j.integer(f.attr_i("trials_per_pair", 0));
  j.key("vary"); j.str(f.r.has_attr("/", "vary") ? f.r.get_attr_string("/", "vary") : "");
  j.key("directions"); j.str(f.attr_s("directions"));
  j.key("spacing"); j.num(f.r.has_attr("/", "spacing") ? f.r.get_attr_double("/", "spacing") : 0);
  j.key("air"); j.nums(f.attr_v("air"));
  j.key("water"); j.nums(f.attr_v("water"));
  j.key("pairs");
  j.begin('{');
  const std::int64_t pairs = table_json(j, f, "/pairs",
                                        {{"pair", Col::i32, 1}, {"direction", Col::i32, 1}, {"cell", Col::f64, 2},
                                         {"start", Col::f64, 3}, {"target", Col::f64, 3}, {"source", Col::i32, 1},
                                         {"test", Col::i32, 1}, {"trials", Col::i32, 1}, {"successes", Col::i32, 1},
                                         {"success_fraction", Col::f64, 1}, {"solved", Col::i32, 1}});
  j.end('}');
  j.key("trials");
  j.begin('{');
  auto cols = kTrialCols;
  cols.insert(cols.begin(), {"pair", Col::i32, 1});
  cols.push_back({"min_distance", Col::f64, 1});
  cols.push_back({"min_range", Col::f64, 1});
  sum.trials = table_json(j, f, "/trials", cols);
  j.end('}');
  // The pairs flown again (grid_replay.hpp): `runs` index the /trials rows.
  j.key("replay");
  if (replay && replay->ok) {
    trajectory_json(j, f, replay->flights, stride, sum);
  } else {
    j.raw("null");
  }
  j.key("replay_note");
  j.str(!replay ? "not flown again (--no-replay)" : replay->ok ? "" : replay->why);
  j.end('}');
  sum.pairs = pairs;
  if (replay) sum.replay_seconds = replay->seconds;
  if (replay && !replay->ok) sum.replay_why = replay->why;
}

void train_json(Json& j, const File& f, FileSummary& sum) {
  j.key("episodes_requested"); j.integer(f.attr_i("episodes_requested", -1));
  j.key("episodes");
  j.begin('{');
  std::vector<std::tuple<std::string, Col, int>> cols = {
      {"episode", Col::i32, 1}, {"return", Col::f64, 1}, {"steps", Col::i32, 1}, {"arrivals", Col::i32, 1},
      {"collision", Col::u8, 1}, {"collision_cause", Col::i32, 1}, {"eval", Col::u8, 1}};
  for (const char* opt : {"t_air", "t_under"})
    if (f.r.exists(std::string("/episodes/") + opt)) cols.push_back({opt, Col::f64, 1});
  sum.trials = table_json(j, f, "/episodes", cols);
  j.end('}');
}

}  // namespace

PageData read_page_data(const ViewCommand& cmd, std::ostream* err) {
  if (cmd.files.empty()) throw UsageError("view: give at least one FILE.h5");
  if (cmd.max_rows < 1) throw UsageError("view: --max-rows must be at least 1");
  std::vector<File> files;
  std::vector<std::string> kinds;
  std::vector<std::unique_ptr<GridReplay>> replays;  // per file; null: no grid, or not flown
  std::int64_t traj_rows = 0;
  for (const auto& p : cmd.files) {
    try {
      File f(p);
      if (!f.r.has_attr("/", "io_format_version") || !f.r.has_attr("/", "kind"))
        f.bad("not a huauv file (no root attributes io_format_version and kind)");
      const std::string kind = f.r.get_attr_string("/", "kind");
      if (kind != "eval" && kind != "grid" && kind != "train")
        f.bad("kind '" + kind + "' is not one huauv view shows (eval, grid, train)");
      if (kind == "eval" && f.r.exists("/trajectory/step")) traj_rows += f.r.rows("/trajectory/step");
      kinds.push_back(kind);
      if (kind == "grid" && cmd.replay_grids) {
        f.need("/pairs/pair", -1, 1);  // the page's own checks come later; these the flights need first
        for (const char* c : {"/trials/pair", "/trials/trial", "/trials/outcome", "/trials/steps"}) f.need(c, -1, 1);
        if (err) *err << "view: " << p << ": flying its " << f.r.rows("/trials/pair")
                      << " trials again for the replay of its cells\n" << std::flush;
        replays.emplace_back(std::make_unique<GridReplay>(replay_grid(p, f.r)));
        const GridReplay& g = *replays.back();
        if (g.ok) traj_rows += g.flights.rows();
        else if (err) *err << "huauv: view: " << p << ": its cells cannot be replayed: " << g.why
                           << "; the page lists their trials and gives the command that flies them\n";
      } else {
        replays.emplace_back();
      }
      files.push_back(std::move(f));
    } catch (const io::IoError& e) {
      throw UsageError(p + ": cannot read: " + e.what());
    }
  }
  // One stride for all files, so that overlaid trials keep the same time base.
  const std::int64_t stride = std::max<std::int64_t>(1, (traj_rows + cmd.max_rows - 1) / cmd.max_rows);
  PageData out;
  Json j;
  j.begin('{');
  j.key("format"); j.integer(1);
  j.key("generator"); j.str("huauv " + version_string());
  j.key("max_rows"); j.integer(cmd.max_rows);
  j.key("files");
  j.begin('[');
  for (std::size_t i = 0; i < files.size(); ++i) {
    const File& f = files[i];
    FileSummary sum;
    sum.path = f.path;
    sum.kind = kinds[i];
    try {
      j.begin('{');
      common_attrs(j, f, kinds[i]);
      scene_json(j, f);
      if (kinds[i] == "eval") eval_json(j, f, stride, sum);
      if (kinds[i] == "grid") grid_json(j, f, replays[i].get(), stride, sum);
      if (kinds[i] == "train") train_json(j, f, sum);
      j.end('}');
    } catch (const io::IoError& e) {
      throw UsageError(f.path + ": cannot read (truncated or damaged?): " + e.what());
    }
    out.files.push_back(sum);
  }
  j.end(']');
  j.end('}');
  out.json = std::move(j.s);
  return out;
}

std::string page_html(const std::string& data_json, const std::string& title) {
  const std::string_view js = viewer_bundle();
  if (js.empty())
    throw std::runtime_error(std::string("huauv view: this binary was built without the viewer page (") +
                             viewer_bundle_missing_reason() +
                             "); run scripts/install_deps.sh (node, npm ci in viewer/) and rebuild");
  Json t;
  t.str_raw(title);  // JSON-escaped is HTML-safe here: no <, >, &
  std::string h;
  h.reserve(data_json.size() + js.size() + 1024);
  h += "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>";
  h += t.s.substr(1, t.s.size() - 2);
  h += "</title>\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       "<meta name=\"generator\" content=\"huauv view\">\n</head><body>\n"
       "<script id=\"huauv-data\" type=\"application/json\">";
  h += data_json;
  h += "</script>\n<script>";
  h += js;
  h += "</script>\n</body></html>\n";
  return h;
}

int run_view_command(const ViewCommand& cmd, std::ostream& out, std::ostream& err) {
  const PageData d = read_page_data(cmd, &err);
  std::string title = "huauv view:";
  for (const auto& f : d.files) {
    title += ' ';  // not " " + name: GCC 12 warns (-Wrestrict) on that
    title += fs::path(f.path).filename().string();
  }
  const std::string html = page_html(d.json, title);
  const fs::path parent = fs::path(cmd.out).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  io::write_file_atomic(cmd.out, html);
  for (const auto& f : d.files) {
    out << f.path << ": " << f.kind << ", " << f.trials << (f.kind == "train" ? " episodes" : " trials");
    if (f.kind == "eval") {
      if (!f.trajectories)
        out << ", no trajectories (--no-trajectories)";
      else if (f.stride > 1)
        out << ", " << f.rows << " trajectory rows, every " << f.stride << "th step kept: " << f.rows_embedded;
      else
        out << ", " << f.rows << " trajectory rows";
    }
    if (f.kind == "grid") {
      out << " in " << f.pairs << " pairs";
      char secs[32];
      std::snprintf(secs, sizeof secs, "%.2f", f.replay_seconds);
      if (f.trajectories && f.stride > 1)
        out << ", flown again in " << secs << " s for the replay: " << f.rows << " trajectory rows, every " << f.stride
            << "th step kept: " << f.rows_embedded;
      else if (f.trajectories)
        out << ", flown again in " << secs << " s for the replay: " << f.rows << " trajectory rows";
      else
        out << ", no replay (" << (f.replay_why.empty() ? "--no-replay" : f.replay_why) << ")";
    }
    out << "\n";
  }
  char size[64];
  std::snprintf(size, sizeof size, "%.2f MB", html.size() / 1e6);
  out << "view: wrote " << cmd.out << " (" << size << ")\n";
  return 0;
}

}  // namespace huauv::view
