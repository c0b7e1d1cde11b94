#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace adm::sim {

/// Wilson score interval for k successes in n trials at z (1.96: 95 %).
std::pair<double, double> wilson(int successes, int trials, double z = 1.96);

/// Paired bootstrap percentile interval of mean(a - b), resampling seeds.
std::pair<double, double> pairedBootstrap(const std::vector<double>& a,
                                          const std::vector<double>& b, int resamples = 2000,
                                          std::uint64_t seed = 1, double level = 0.95);

}  // namespace adm::sim
