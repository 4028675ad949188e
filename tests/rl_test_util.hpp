// Shared by the tests of lib/rl's arithmetic (test_rl_numerics.cpp, test_rl_threads.cpp).
#pragma once
#include <Eigen/Core>

#include "common/rng.hpp"

namespace huauv::test {

// An r x c matrix of uniform draws in [-1, 1], column by column.
inline Eigen::MatrixXf random_matrix(Rng& rng, int r, int c) {
  Eigen::MatrixXf m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = static_cast<float>(rng.uniform(-1, 1));
  return m;
}

}  // namespace huauv::test
