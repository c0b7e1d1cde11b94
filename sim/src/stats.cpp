#include "adm/sim/stats.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace adm::sim {

std::pair<double, double> wilson(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials;
  const double p = successes / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::pair<double, double> pairedBootstrap(const std::vector<double>& a,
                                          const std::vector<double>& b, int resamples,
                                          std::uint64_t seed, double level) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n == 0) return {0.0, 0.0};
  std::mt19937_64 rng(seed);
  std::vector<double> means;
  means.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = rng() % n;
      sum += a[j] - b[j];
    }
    means.push_back(sum / static_cast<double>(n));
  }
  std::sort(means.begin(), means.end());
  const double tail = (1.0 - level) / 2.0;
  const auto at = [&](double q) {
    return means[std::min(means.size() - 1,
                          static_cast<std::size_t>(q * static_cast<double>(means.size())))];
  };
  return {at(tail), at(1.0 - tail)};
}

}  // namespace adm::sim
