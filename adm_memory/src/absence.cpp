#include "adm/memory/absence.hpp"

#include <algorithm>

namespace adm::memory {

bool sightedNear(const std::vector<Sighting>& seen, const std::string& class_name,
                 const Position& spot, double radius) {
  return std::any_of(seen.begin(), seen.end(), [&](const Sighting& s) {
    return s.class_name == class_name && (s.position - spot).head<2>().norm() < radius;
  });
}

}  // namespace adm::memory
