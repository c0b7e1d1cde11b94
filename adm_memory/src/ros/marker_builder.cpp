#include "marker_builder.hpp"

#include <algorithm>
#include <array>
#include <sstream>

namespace adm::memory {
namespace {

std_msgs::ColorRGBA rgba(float r, float g, float b, float a = 1.0F) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

visualization_msgs::Marker baseMarker(const std::string& ns, int id, int type,
                                      const std::string& frame, const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  return m;
}

geometry_msgs::Point point(const Position& p, double z_offset = 0.0) {
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  out.z = p.z() + z_offset;
  return out;
}

}  // namespace

std_msgs::ColorRGBA MarkerBuilder::classColor(const std::string& class_name,
                                              const StaticMemory& statics) {
  static const std::array<std::pair<const char*, std_msgs::ColorRGBA>, 6> kNamed{{
      {"red", rgba(0.90F, 0.15F, 0.15F)},
      {"blue", rgba(0.15F, 0.35F, 0.95F)},
      {"green", rgba(0.15F, 0.75F, 0.25F)},
      {"yellow", rgba(0.95F, 0.85F, 0.10F)},
      {"orange", rgba(1.00F, 0.55F, 0.10F)},
      {"white", rgba(0.90F, 0.90F, 0.90F)},
  }};
  for (const auto& [name, color] : kNamed) {
    if (class_name.find(name) != std::string::npos) return color;
  }
  static const std::array<std_msgs::ColorRGBA, 4> kPalette{
      {rgba(0.6F, 0.3F, 0.8F), rgba(0.2F, 0.8F, 0.8F), rgba(0.8F, 0.5F, 0.3F),
       rgba(0.5F, 0.8F, 0.2F)}};
  const auto& classes = statics.classes();
  const auto index = static_cast<std::size_t>(
      std::find(classes.begin(), classes.end(), class_name) - classes.begin());
  return kPalette[index % kPalette.size()];
}

visualization_msgs::MarkerArray MarkerBuilder::build(const DynamicMemory& memory,
                                                     const std::string& frame,
                                                     const ros::Time& stamp) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray out;
  const StaticMemory& statics = memory.staticMemory();

  Marker entities = baseMarker("entities", 0, Marker::SPHERE_LIST, frame, stamp);
  entities.scale.x = entities.scale.y = entities.scale.z = 0.15;
  Marker candidates = baseMarker("candidates", 0, Marker::CUBE_LIST, frame, stamp);
  candidates.scale.x = candidates.scale.y = candidates.scale.z = 0.06;

  std::set<EntityId> labelled;
  for (const auto& record : memory.records()) {
    const Candidate* best = record.belief.best();
    const double confidence = best == nullptr ? 0.0 : std::min(1.0, best->support);
    std_msgs::ColorRGBA color = classColor(record.class_name, statics);
    color.a = static_cast<float>(0.15 + 0.85 * confidence);
    entities.points.push_back(point(record.position, 0.075));
    entities.colors.push_back(color);
    for (const auto& candidate : record.belief.candidates()) {
      std_msgs::ColorRGBA c = classColor(record.class_name, statics);
      c.a = static_cast<float>(0.2 + 0.6 * std::min(1.0, candidate.support));
      candidates.points.push_back(point(candidate.position, 0.03));
      candidates.colors.push_back(c);
    }
    Marker label =
        baseMarker("labels", static_cast<int>(record.id), Marker::TEXT_VIEW_FACING, frame, stamp);
    label.pose.position = point(record.position, 0.3);
    label.scale.z = 0.12;
    label.color = rgba(1, 1, 1);
    std::ostringstream text;
    text << '#' << record.id << ' ' << toString(record.status);
    text.precision(2);
    text << ' ' << std::fixed << confidence;
    label.text = text.str();
    out.markers.push_back(label);
    labelled.insert(record.id);
  }
  for (const EntityId gone : labelled_) {
    if (labelled.count(gone)) continue;
    Marker del =
        baseMarker("labels", static_cast<int>(gone), Marker::TEXT_VIEW_FACING, frame, stamp);
    del.action = Marker::DELETE;
    out.markers.push_back(del);
  }
  labelled_ = std::move(labelled);
  // An empty *_LIST marker is invalid in rviz: delete it instead.
  for (Marker* list : {&entities, &candidates}) {
    if (list->points.empty()) list->action = Marker::DELETE;
    out.markers.push_back(*list);
  }

  Marker stations = baseMarker("stations", 0, Marker::CUBE_LIST, frame, stamp);
  stations.scale.x = stations.scale.y = 0.35;
  stations.scale.z = 0.05;
  int station_index = 0;
  for (const auto& station : statics.stations()) {
    stations.points.push_back(point(station.position, 0.025));
    stations.colors.push_back(station.accepts.empty()
                                  ? rgba(0.6F, 0.6F, 0.6F, 0.8F)
                                  : classColor(station.accepts.front(), statics));
    stations.colors.back().a = 0.6F;
    Marker label =
        baseMarker("station_labels", station_index++, Marker::TEXT_VIEW_FACING, frame, stamp);
    label.pose.position = point(station.position, 0.6);  // above any delivered entity label
    label.scale.z = 0.12;
    label.color = rgba(1.0F, 1.0F, 0.6F);
    label.text = station.id;
    out.markers.push_back(label);
  }
  for (std::size_t i = statics.stations().size(); i < stations_shown_; ++i) {
    Marker del =
        baseMarker("station_labels", static_cast<int>(i), Marker::TEXT_VIEW_FACING, frame, stamp);
    del.action = Marker::DELETE;
    out.markers.push_back(del);
  }
  stations_shown_ = statics.stations().size();
  if (stations.points.empty()) stations.action = Marker::DELETE;
  out.markers.push_back(stations);
  return out;
}

}  // namespace adm::memory
