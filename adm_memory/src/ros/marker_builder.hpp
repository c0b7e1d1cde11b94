#pragma once

#include <set>
#include <string>

#include <ros/time.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include "adm/memory/dynamic_memory.hpp"

namespace adm::memory {

/// Builds the rviz view of memory: entities colored by class with opacity by confidence,
/// a label with id and status per entity, candidate poses, and the stations of M^s.
/// Marker ids are stable; labels of entities that left memory are deleted explicitly.
class MarkerBuilder {
 public:
  visualization_msgs::MarkerArray build(const DynamicMemory& memory, const std::string& frame,
                                        const ros::Time& stamp);

  /// Color of a class: named colors in the class name win, otherwise a fixed palette.
  static std_msgs::ColorRGBA classColor(const std::string& class_name, const StaticMemory& statics);

 private:
  std::set<EntityId> labelled_;  ///< label ids in rviz after the last build
  std::size_t stations_shown_ = 0;
};

}  // namespace adm::memory
