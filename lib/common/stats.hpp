// Mean and standard deviation over the trials of an evaluation (the paper's "mean ± std over
// 100 trials", docs/model.md §7), in one place so that `huauv eval` and `huauv report` agree to the bit.
#pragma once
#include <cmath>
#include <vector>

namespace huauv {

struct MeanStd {
  double mean = 0, std = 0;
};

// Sum in order, divided by the count; `empty` when v is empty.
inline double mean(const std::vector<double>& v, double empty) {
  if (v.empty()) return empty;
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

// Population std (numpy's default, ddof = 0) about mean(v); both are `empty` when v is empty.
inline MeanStd mean_std(const std::vector<double>& v, double empty) {
  if (v.empty()) return {empty, empty};
  const double m = mean(v, empty);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return {m, std::sqrt(s / v.size())};
}

}  // namespace huauv
