// Test helper for tests/fewseed_stats_check.py: reads one request a line from stdin and prints
// one JSON object a line with lib/common/fewseed_stats's answer, so Python can hold it against
// scipy.stats. Requests (whitespace-separated; x and y are value lists):
//   mean x | iqm x | iqm_frac x | trim p x | quantile p x | ndtri p | wilson k n confidence
//   poi nx x y | boot_mean seed B x | boot_iqm seed B x | boot_poi seed B nx x y | summary seed B x
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/fewseed_stats.hpp"

using namespace huauv::stats;

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string interval(const Interval& i) {
  std::string s = "[";  // appended, not "[" + ...: GCC 12 warns falsely (-Wrestrict) on that
  s += num(i.lo);
  s += ", ";
  s += num(i.hi);
  return s + "]";
}

std::vector<double> rest(std::istringstream& in) {
  std::vector<double> v;
  for (double d; in >> d;) v.push_back(d);
  return v;
}

std::string answer(const std::string& line) {
  std::istringstream in(line);
  std::string op;
  in >> op;
  if (op == "mean") return num(mean(rest(in)));
  if (op == "iqm") return num(interquartile_mean(rest(in)));
  if (op == "iqm_frac") return num(interquartile_mean_fractional(rest(in)));
  if (op == "trim") {
    double p;
    in >> p;
    return num(trimmed_mean(rest(in), p));
  }
  if (op == "quantile") {
    double p;
    in >> p;
    std::vector<double> x = rest(in);
    std::sort(x.begin(), x.end());
    return num(quantile_sorted(x, p));
  }
  if (op == "ndtri") {
    double p;
    in >> p;
    return num(normal_quantile(p));
  }
  if (op == "wilson") {
    std::uint64_t k, n;
    double c;
    in >> k >> n >> c;
    return interval(wilson_interval(k, n, c));
  }
  if (op == "poi" || op == "boot_poi") {
    BootstrapOptions opt;
    if (op == "boot_poi") in >> opt.seed >> opt.resamples;
    std::size_t nx;
    in >> nx;
    std::vector<double> all = rest(in);
    if (nx > all.size()) throw std::invalid_argument("nx larger than the values");
    const std::vector<double> x(all.begin(), all.begin() + nx), y(all.begin() + nx, all.end());
    if (op == "poi") return num(probability_of_improvement(x, y));
    return interval(bootstrap_improvement_interval(x, y, opt));
  }
  if (op == "boot_mean" || op == "boot_iqm" || op == "summary") {
    BootstrapOptions opt;
    in >> opt.seed >> opt.resamples;
    const std::vector<double> x = rest(in);
    if (op == "boot_mean") return interval(bootstrap_interval(x, [](std::span<const double> v) { return mean(v); }, opt));
    if (op == "boot_iqm")
      return interval(bootstrap_interval(x, [](std::span<const double> v) { return interquartile_mean(v); }, opt));
    const SeedSummary s = summarize_seeds(x, opt);
    std::string out = "{\"n\": " + std::to_string(s.n) + ", \"mean\": " + num(s.mean);
    out += ", \"iqm\": " + (s.iqm ? num(*s.iqm) : "null");
    out += ", \"mean_ci\": " + (s.mean_ci ? interval(*s.mean_ci) : "null");
    out += ", \"iqm_ci\": " + (s.iqm_ci ? interval(*s.iqm_ci) : "null");
    out += ", \"seed_count\": " + std::to_string(static_cast<int>(s.seed_count)) + "}";
    return out;
  }
  throw std::invalid_argument("unknown request '" + op + "'");
}

}  // namespace

int main() {
  for (std::string line; std::getline(std::cin, line);) {
    if (line.empty()) continue;
    try {
      std::cout << "{\"result\": " << answer(line) << "}\n";
    } catch (const std::exception& e) {
      std::cerr << "fewseed_stats_dump: " << e.what() << " in: " << line << "\n";
      return 2;
    }
  }
  return 0;
}
