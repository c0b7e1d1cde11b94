#pragma once

#include <string>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/skills.hpp"
#include "adm/planner/types.hpp"

namespace adm::planner::testing {

inline memory::StaticMemory statics() {
  return memory::StaticMemory({"red_can", "blue_can"},
                              {{"bin_red", Eigen::Vector3d(3, 1, 0), 0.0, {"red_can"}},
                               {"bin_blue", Eigen::Vector3d(3, -1, 0), 0.0, {"blue_can"}}});
}

inline std::map<std::string, SkillProfile> profiles() {
  return loadSkillProfiles(std::string(ADM_CONFIG_DIR) + "/skills.yaml");
}

inline MemoryRecord record(EntityId id, const std::string& cls, double x, double y,
                           double support = 0.9, Status status = Status::kObserved,
                           Time stamp = 0.0) {
  MemoryRecord r;
  r.id = id;
  r.class_name = cls;
  r.position = Eigen::Vector3d(x, y, 0);
  r.support = support;
  r.status = status;
  r.stamp = stamp;
  return r;
}

inline Step step(const std::string& skill, EntityId entity = 0, const std::string& station = "") {
  return Step{skill, entity, station, std::nullopt};
}

}  // namespace adm::planner::testing
