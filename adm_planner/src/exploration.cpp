#include "adm/planner/exploration.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace adm::planner {
namespace {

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

bool isFree(int value) { return value >= 0 && value < kOccupiedThreshold; }

bool standableAt(const FloorMap& map, const FloorMap& low, double x, double y) {
  return (map.empty() || map.at(x, y, 100) < kOccupiedThreshold) &&
         (low.empty() || low.at(x, y, -1) < kOccupiedThreshold);
}

FloorMap withLowObstacles(FloorMap map, const FloorMap& low) {
  if (low.empty()) return map;
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      const Eigen::Vector2d c = map.centre(col, row);
      if (low.at(c.x(), c.y(), -1) >= kOccupiedThreshold) {
        map.data[static_cast<std::size_t>(row) * map.width + col] = 100;
      }
    }
  }
  return map;
}

FloorMap unknownFloor(const FloorMap& map, const FloorMap& robot_seen, const FloorMap& drone_seen) {
  FloorMap unknown = map;
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * map.width + col;
      const Eigen::Vector2d c = map.centre(col, row);
      const bool seen = robot_seen.at(c.x(), c.y(), -1) == 0 ||
                        (!drone_seen.empty() && drone_seen.at(c.x(), c.y(), -1) == 0);
      unknown.data[i] = isFree(map.data[i]) && !seen ? -1 : 0;
    }
  }
  return unknown;
}

bool inRange(double squared_distance, const LookoutConfig& config) {
  return squared_distance >= config.view_near * config.view_near &&
         squared_distance <= config.view_far * config.view_far;
}

bool withinFov(double bearing, double heading, const LookoutConfig& config) {
  double off = bearing - heading;  // both in [-pi, pi]: one turn at most either way
  if (off > M_PI) off -= 2.0 * M_PI;
  if (off < -M_PI) off += 2.0 * M_PI;
  return std::abs(off) <= config.half_fov;
}

bool inView(const Pose2D& pose, const Eigen::Vector2d& cell, const LookoutConfig& config) {
  const Eigen::Vector2d d = cell - Eigen::Vector2d(pose.x, pose.y);
  return inRange(d.squaredNorm(), config) &&
         withinFov(std::atan2(d.y(), d.x()), wrapAngle(pose.yaw), config);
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
           isFree(map.data[index(col, row)]);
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
  std::vector<double> headings;
  for (int h = 0; h < config.headings; ++h) {
    headings.push_back(wrapAngle(2.0 * M_PI * h / config.headings));
  }
  // Unknown cells per box in O(1) (a summed-area table): once the floor is mostly seen, most
  // lookouts have too few in reach to be counted cell by cell.
  const int uw = unknown.width;
  std::vector<int> sums(static_cast<std::size_t>((uw + 1) * (unknown.height + 1)), 0);
  const auto sum = [&sums, uw](int c, int r) -> int& {
    return sums[static_cast<std::size_t>(r * (uw + 1) + c)];
  };
  for (int r = 0; r < unknown.height; ++r) {
    for (int c = 0; c < uw; ++c) {
      const int here = unknown.data[static_cast<std::size_t>(r) * uw + c] == -1 ? 1 : 0;
      sum(c + 1, r + 1) = here + sum(c + 1, r) + sum(c, r + 1) - sum(c, r);
    }
  }
  const auto unknownIn = [&sum](int c0, int r0, int c1, int r1) {
    return sum(c1 + 1, r1 + 1) - sum(c0, r1 + 1) - sum(c1 + 1, r0) + sum(c0, r0);
  };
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
      const int ucol =
          static_cast<int>(std::floor((at.x() - unknown.origin.x()) / unknown.resolution));
      const int urow =
          static_cast<int>(std::floor((at.y() - unknown.origin.y()) / unknown.resolution));
      const int c0 = std::max(0, ucol - view), c1 = std::min(unknown.width - 1, ucol + view);
      const int r0 = std::max(0, urow - view), r1 = std::min(unknown.height - 1, urow + view);
      if (c0 > c1 || r0 > r1 || unknownIn(c0, r0, c1, r1) < config.min_unknown_cells) continue;
      std::vector<int> counts(headings.size(), 0);
      for (int r = r0; r <= r1; ++r) {
        for (int c = c0; c <= c1; ++c) {
          if (unknown.data[static_cast<std::size_t>(r) * unknown.width + c] != -1) continue;
          const Eigen::Vector2d d = unknown.centre(c, r) - at;
          if (!inRange(d.squaredNorm(), config)) continue;
          const double bearing = std::atan2(d.y(), d.x());
          for (std::size_t h = 0; h < headings.size(); ++h) {
            if (withinFov(bearing, headings[h], config)) ++counts[h];
          }
        }
      }
      for (std::size_t h = 0; h < headings.size(); ++h) {
        if (counts[h] < config.min_unknown_cells) continue;
        best = std::max(best, counts[h]);
        candidates.push_back({{at.x(), at.y(), headings[h]}, counts[h], path[index(col, row)]});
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
