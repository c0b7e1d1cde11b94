#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "adm/planner/types.hpp"

namespace adm::planner {

/// An occupancy grid as nav_msgs/OccupancyGrid lays it out: row-major from the corner of
/// cell 0, -1 unknown, 0 to 100 occupied.
struct FloorMap {
  double resolution = 0.05;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  int width = 0;
  int height = 0;
  std::vector<std::int8_t> data;

  bool empty() const { return data.empty(); }
  /// The cell's value at a map point, or `outside` off the grid.
  int at(double x, double y, int outside) const;
  Eigen::Vector2d centre(int col, int row) const;
};

/// Cell values from here up are obstacles: map_server's occupied_thresh (0.65) on 0..100.
inline constexpr int kOccupiedThreshold = 65;

/// Open floor: known, and below the occupied threshold.
bool isFree(int value);

/// Whether the robot may stand at (x, y): below the occupied threshold on the LiDAR's `map`
/// (off it: no; unknown passes, since a SLAM map is mostly unknown at first) and on `low`, the
/// depth camera's grid of what lies below the LiDAR's plane (off it: not seen yet, so yes).
/// An empty grid is no grid, and passes.
bool standableAt(const FloorMap& map, const FloorMap& low, double x, double y);

/// `map` with 100 on each cell whose centre `low` marks an obstacle: where a lookout's
/// footprint must not lie.
FloorMap withLowObstacles(FloorMap map, const FloorMap& low);

/// Where the robot can look for what the drone never saw, and how.
struct LookoutConfig {
  double footprint_radius = 0.22;  ///< m: a lookout's disc must be free on the map
  double view_near = 0.3;          ///< m: the camera sees the floor from here ...
  double view_far = 1.5;           ///< m: ... to here (its absence_range) ...
  double half_fov = 0.6;           ///< rad: ... within this of its heading
  int headings = 8;                ///< per candidate, evenly around
  double candidate_step = 0.25;    ///< m between candidate lookouts
  int min_unknown_cells = 20;      ///< fewer unknown cells in view is not worth the drive
  /// A lookout seeing at least this share of the best one's unknown cells counts as good as
  /// it: of those, the nearest is chosen.
  double good_enough = 0.8;
};

/// A pose to look from, and what it would see.
struct Lookout {
  Pose2D pose;
  int unknown_cells = 0;  ///< in its view
  double distance = 0.0;  ///< m of free path from the robot
};

/// The floor nobody has seen, on `map`'s cells: -1 where the map is free (the LiDAR saw open
/// floor there) but neither the robot's camera (`robot_seen`, -1 unknown, 0 seen) nor the
/// drone (`drone_seen`, the same) saw it, 0 elsewhere. Off either seen grid is not seen;
/// an empty `drone_seen` is a drone that has seen nothing.
FloorMap unknownFloor(const FloorMap& map, const FloorMap& robot_seen, const FloorMap& drone_seen);

/// Whether the cell centre `cell` lies in the view of a camera at `pose`: `view_near` to
/// `view_far` away (inRange) and within `half_fov` of its heading (withinFov).
bool inView(const Pose2D& pose, const Eigen::Vector2d& cell, const LookoutConfig& config);
/// The view's range, on the squared distance (no square root per cell).
bool inRange(double squared_distance, const LookoutConfig& config);
/// The view's field, for a bearing and a heading both in [-pi, pi].
bool withinFov(double bearing, double heading, const LookoutConfig& config);

/// `unknown` with every cell in view of the `visited` lookouts marked 0: the robot looked
/// there, and what is still unknown in those views is hidden from where it can stand.
FloorMap lookedAt(FloorMap unknown, const std::vector<Pose2D>& visited,
                  const LookoutConfig& config);

/// The lookout to explore from: among the poses the robot can reach on `map` (a free disc of
/// `footprint_radius` every `candidate_step`, joined by free cells), at each of `headings`,
/// those that see at least `good_enough` of the most unknown cells any sees (and at least
/// `min_unknown_cells`); of them the nearest by path. nullopt when none sees enough.
std::optional<Lookout> chooseLookout(const FloorMap& map, const FloorMap& unknown,
                                     const Eigen::Vector2d& robot, const LookoutConfig& config);

}  // namespace adm::planner
