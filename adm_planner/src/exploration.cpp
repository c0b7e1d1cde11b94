#include "adm/planner/exploration.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace adm::planner {
namespace {

/// A map cell the robot may cross: known, and below the occupied threshold (65, as the
/// executor's and the validator's checks).
bool freeValue(int value) { return value >= 0 && value < 65; }

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

int FloorMap::at(double x, double y, int outside) const {
  const int col = static_cast<int>(std::floor((x - origin.x()) / resolution));
  const int row = static_cast<int>(std::floor((y - origin.y()) / resolution));
  if (col < 0 || row < 0 || col >= width || row >= height) return outside;
  return data[static_cast<std::size_t>(row) * width + col];
}

Eigen::Vector2d FloorMap::centre(int col, int row) const {
  return origin + resolution * Eigen::Vector2d(col + 0.5, row + 0.5);
}

FloorMap unknownFloor(const FloorMap& map, const FloorMap& robot_seen, const FloorMap& drone_seen) {
  FloorMap unknown = map;
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * map.width + col;
      const Eigen::Vector2d c = map.centre(col, row);
      const bool seen = robot_seen.at(c.x(), c.y(), -1) == 0 ||
                        (!drone_seen.empty() && drone_seen.at(c.x(), c.y(), -1) == 0);
      unknown.data[i] = freeValue(map.data[i]) && !seen ? -1 : 0;
    }
  }
  return unknown;
}

bool inView(const Pose2D& pose, const Eigen::Vector2d& cell, const LookoutConfig& config) {
  const Eigen::Vector2d d = cell - Eigen::Vector2d(pose.x, pose.y);
  const double distance = d.norm();
  if (distance < config.view_near || distance > config.view_far) return false;
  return std::abs(wrapAngle(std::atan2(d.y(), d.x()) - pose.yaw)) <= config.half_fov;
}

FloorMap lookedAt(FloorMap unknown, const std::vector<Pose2D>& visited,
                  const LookoutConfig& config) {
  for (int row = 0; row < unknown.height; ++row) {
    for (int col = 0; col < unknown.width; ++col) {
      std::int8_t& value = unknown.data[static_cast<std::size_t>(row) * unknown.width + col];
      if (value != -1) continue;
      const Eigen::Vector2d c = unknown.centre(col, row);
      for (const Pose2D& pose : visited) {
        if (inView(pose, c, config)) value = 0;
      }
    }
  }
  return unknown;
}

std::optional<Lookout> chooseLookout(const FloorMap& map, const FloorMap& unknown,
                                     const Eigen::Vector2d& robot, const LookoutConfig& config) {
  if (map.empty() || unknown.empty() || !(map.resolution > 0.0) || config.headings <= 0) {
    return std::nullopt;
  }
  const double res = map.resolution;
  const auto index = [&map](int col, int row) {
    return static_cast<std::size_t>(row) * map.width + col;
  };
  const auto free_at = [&](int col, int row) {
    return col >= 0 && row >= 0 && col < map.width && row < map.height &&
           freeValue(map.data[index(col, row)]);
  };
  // Path lengths over free cells from the robot's cell (Dijkstra, 8 neighbours).
  const int start_col = static_cast<int>(std::floor((robot.x() - map.origin.x()) / res));
  const int start_row = static_cast<int>(std::floor((robot.y() - map.origin.y()) / res));
  if (start_col < 0 || start_row < 0 || start_col >= map.width || start_row >= map.height) {
    return std::nullopt;
  }
  std::vector<double> path(map.data.size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  path[index(start_col, start_row)] = 0.0;
  open.emplace(0.0, index(start_col, start_row));
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > path[i]) continue;
    const int col = static_cast<int>(i % map.width);
    const int row = static_cast<int>(i / map.width);
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if ((dr == 0 && dc == 0) || !free_at(col + dc, row + dr)) continue;
        const double next = d + res * std::hypot(dc, dr);
        const std::size_t j = index(col + dc, row + dr);
        if (next < path[j]) {
          path[j] = next;
          open.emplace(next, j);
        }
      }
    }
  }
  // The offsets of a footprint disc, and of the cells a lookout could see.
  const int reach = static_cast<int>(std::ceil(config.footprint_radius / res));
  const int view = static_cast<int>(std::ceil(config.view_far / unknown.resolution)) + 1;
  const int step = std::max(1, static_cast<int>(std::lround(config.candidate_step / res)));
  std::vector<Lookout> candidates;
  int best = 0;
  for (int row = 0; row < map.height; row += step) {
    for (int col = 0; col < map.width; col += step) {
      if (!std::isfinite(path[index(col, row)])) continue;
      bool disc_free = true;
      for (int dr = -reach; dr <= reach && disc_free; ++dr) {
        for (int dc = -reach; dc <= reach && disc_free; ++dc) {
          if (std::hypot(dc, dr) * res <= config.footprint_radius) {
            disc_free = free_at(col + dc, row + dr);
          }
        }
      }
      if (!disc_free) continue;
      const Eigen::Vector2d at = map.centre(col, row);
      std::vector<int> counts(static_cast<std::size_t>(config.headings), 0);
      const int ucol =
          static_cast<int>(std::floor((at.x() - unknown.origin.x()) / unknown.resolution));
      const int urow =
          static_cast<int>(std::floor((at.y() - unknown.origin.y()) / unknown.resolution));
      for (int r = std::max(0, urow - view); r <= std::min(unknown.height - 1, urow + view); ++r) {
        for (int c = std::max(0, ucol - view); c <= std::min(unknown.width - 1, ucol + view); ++c) {
          if (unknown.data[static_cast<std::size_t>(r) * unknown.width + c] != -1) continue;
          for (int h = 0; h < config.headings; ++h) {
            const Pose2D pose{at.x(), at.y(), wrapAngle(2.0 * M_PI * h / config.headings)};
            if (inView(pose, unknown.centre(c, r), config)) ++counts[static_cast<std::size_t>(h)];
          }
        }
      }
      for (int h = 0; h < config.headings; ++h) {
        const int n = counts[static_cast<std::size_t>(h)];
        if (n < config.min_unknown_cells) continue;
        best = std::max(best, n);
        candidates.push_back({{at.x(), at.y(), wrapAngle(2.0 * M_PI * h / config.headings)},
                              n,
                              path[index(col, row)]});
      }
    }
  }
  std::optional<Lookout> chosen;
  for (const Lookout& candidate : candidates) {
    if (candidate.unknown_cells < config.good_enough * best) continue;
    if (!chosen || candidate.distance < chosen->distance ||
        (candidate.distance == chosen->distance &&
         candidate.unknown_cells > chosen->unknown_cells)) {
      chosen = candidate;
    }
  }
  return chosen;
}

}  // namespace adm::planner
