#pragma once
// Portable random draws: the standard distributions differ between
// standard libraries, and a fixed seed must give the same numbers
// everywhere (a fit's starts, a bootstrap's replicates).

#include <cmath>
#include <numbers>
#include <random>

namespace octoarm {

// Uniform in [0, 1): the generator's top 53 bits.
inline double UnitDraw(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Standard normal by Box-Muller (one of the pair; 1 - u keeps the log finite).
inline double GaussianDraw(std::mt19937_64& rng) {
  const double u = 1.0 - UnitDraw(rng), v = UnitDraw(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

}  // namespace octoarm
