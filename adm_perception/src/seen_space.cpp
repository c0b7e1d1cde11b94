#include "adm/perception/seen_space.hpp"

#include <algorithm>
#include <cmath>

namespace adm::perception {

SeenSpace::SeenSpace(const SeenSpaceConfig& config) : config_(config), tree_(config.resolution) {
  tree_.setProbHit(config.prob_hit);
  tree_.setProbMiss(config.prob_miss);
  tree_.setClampingThresMin(config.clamp_min);
  tree_.setClampingThresMax(config.clamp_max);
  // OctoMap updates only the voxels inside its bounding box when it is in use; x and y stay
  // well within its key range (2^15 voxels each way: 655 m at 2 cm).
  octomap::point3d low(-500.0F, -500.0F, -500.0F);
  octomap::point3d high(500.0F, 500.0F, static_cast<float>(config.max_height));
  tree_.setBBXMin(low);
  tree_.setBBXMax(high);
  tree_.useBBXLimit(true);
}

int pixelStride(int width, int height, int rays) {
  if (rays <= 0 || width <= 0 || height <= 0) return 1;
  const double pixels = static_cast<double>(width) * height;
  return std::max(1, static_cast<int>(std::lround(std::sqrt(pixels / rays))));
}

void SeenSpace::insert(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& origin,
                       double stamp) {
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) {
    cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                    static_cast<float>(p.z()));
  }
  const octomap::point3d from(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                              static_cast<float>(origin.z()));
  // OctoMap's own split: a voxel that some ray ends in is occupied for this frame, never
  // also free (computeUpdate prefers the hits).
  octomap::KeySet free_cells, occupied_cells;
  tree_.computeUpdate(cloud, from, free_cells, occupied_cells, config_.max_range);
  for (const auto& key : free_cells) {
    tree_.updateNode(key, false);
    last_seen_[key] = stamp;
  }
  for (const auto& key : occupied_cells) {
    tree_.updateNode(key, true);
    last_seen_[key] = stamp;
  }
}

void SeenSpace::insertDepth(const cv::Mat& depth_m, const CameraModel& camera,
                            const Eigen::Isometry3d& map_from_camera, double stamp,
                            const std::vector<Footprint>& robot) {
  std::vector<Eigen::Vector3d> points;
  const int stride = pixelStride(depth_m.cols, depth_m.rows, config_.rays_per_frame);
  for (int v = stride / 2; v < depth_m.rows; v += stride) {
    for (int u = stride / 2; u < depth_m.cols; u += stride) {
      const float z = depth_m.at<float>(v, u);
      if (!std::isfinite(z) || z <= 0.0F) continue;  // no return: nothing is known on the ray
      const Eigen::Vector3d p = map_from_camera * backProject(u, v, z, camera);
      const auto on_robot = [&p](const Footprint& part) { return part.covers(p); };
      if (std::none_of(robot.begin(), robot.end(), on_robot)) points.push_back(p);
    }
  }
  insert(points, map_from_camera.translation(), stamp);
}

bool wholeVoxelInside(const Eigen::Vector3d& centre, double step, const Eigen::Vector3d& base,
                      double radius, double height) {
  constexpr double kSlack = 1e-9;  // a face on the boundary is inside
  const double half = step / 2.0;
  return std::hypot(centre.x() - base.x(), centre.y() - base.y()) + half * std::sqrt(2.0) <=
             radius + kSlack &&
         centre.z() - half >= base.z() - kSlack && centre.z() + half <= base.z() + height + kSlack;
}

VolumeEvidence SeenSpace::cylinder(const Eigen::Vector3d& base, double radius, double height,
                                   double since) const {
  VolumeEvidence evidence;
  const double step = tree_.getResolution();
  // OctoMap's voxel centres are at (i + 0.5) x resolution.
  const auto index = [&](double c) { return static_cast<int>(std::floor(c / step)); };
  const auto centre = [&](int i) { return (i + 0.5) * step; };
  for (int i = index(base.x() - radius); i <= index(base.x() + radius); ++i) {
    for (int j = index(base.y() - radius); j <= index(base.y() + radius); ++j) {
      for (int k = index(base.z()); k <= index(base.z() + height); ++k) {
        const Eigen::Vector3d c(centre(i), centre(j), centre(k));
        if (!wholeVoxelInside(c, step, base, radius, height)) continue;
        octomap::OcTreeKey key;
        if (!tree_.coordToKeyChecked(c.x(), c.y(), c.z(), key)) continue;
        ++evidence.voxels;
        const octomap::OcTreeNode* node = tree_.search(key);
        const auto seen = last_seen_.find(key);
        if (node == nullptr || seen == last_seen_.end()) {
          ++evidence.unknown;
        } else if (tree_.isNodeOccupied(node)) {
          ++evidence.occupied;
        } else if (seen->second < since) {
          ++evidence.stale;
        }
      }
    }
  }
  return evidence;
}

std::vector<Eigen::Vector3d> SeenSpace::occupiedCentres(double z_from, double z_to) const {
  std::vector<Eigen::Vector3d> centres;
  for (auto it = tree_.begin_leafs(), end = tree_.end_leafs(); it != end; ++it) {
    if (tree_.isNodeOccupied(*it) && it.getZ() >= z_from && it.getZ() <= z_to) {
      centres.emplace_back(it.getX(), it.getY(), it.getZ());
    }
  }
  return centres;
}

VolumeEvidence containerVolume(const SeenSpace& space, const Eigen::Vector3d& spot, double radius,
                               double height, double since) {
  const double above_floor = 1.5 * space.resolution();
  const Eigen::Vector3d base(spot.x(), spot.y(), std::max(0.0, spot.z() - height / 2.0));
  return space.cylinder(base + Eigen::Vector3d(0.0, 0.0, above_floor), radius, height - above_floor,
                        since);
}

FloorGrid seenBox(const SeenSpace& space, double cell) {
  FloorGrid grid;
  grid.cell = cell;
  if (space.tree().size() == 0) return grid;
  double min_x, min_y, min_z, max_x, max_y, max_z;
  space.tree().getMetricMin(min_x, min_y, min_z);
  space.tree().getMetricMax(max_x, max_y, max_z);
  grid.origin = Eigen::Vector2d(std::floor(min_x / cell) * cell, std::floor(min_y / cell) * cell);
  grid.width = static_cast<int>(std::ceil((max_x - grid.origin.x()) / cell));
  grid.height = static_cast<int>(std::ceil((max_y - grid.origin.y()) / cell));
  return grid;
}

FloorGrid lowObstacles(const SeenSpace& space, FloorGrid grid, double z_from, double z_to) {
  const double cell = grid.cell;
  grid.data.assign(static_cast<std::size_t>(std::max(0, grid.width) * std::max(0, grid.height)), 0);
  if (grid.data.empty() || !(cell > 0.0)) return grid;
  for (const auto& c : space.occupiedCentres(z_from, z_to)) {
    const int col = static_cast<int>(std::floor((c.x() - grid.origin.x()) / cell));
    const int row = static_cast<int>(std::floor((c.y() - grid.origin.y()) / cell));
    if (col < 0 || row < 0 || col >= grid.width || row >= grid.height) continue;
    grid.data[static_cast<std::size_t>(row) * grid.width + col] = 100;
  }
  return grid;
}

FloorGrid floorSeen(const SeenSpace& space, FloorGrid grid, double floor_band) {
  const double cell = grid.cell;
  grid.data.assign(static_cast<std::size_t>(std::max(0, grid.width) * std::max(0, grid.height)),
                   -1);
  if (grid.data.empty() || !(cell > 0.0)) return grid;
  const octomap::OcTree& tree = space.tree();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    // A leaf may be a pruned block, deeper and wider than a cell: it counts when it reaches
    // down into the band, on every cell its footprint covers.
    const double half = it.getSize() / 2.0;
    if (it.getZ() - half > floor_band && !tree.isNodeOccupied(*it)) continue;
    const int col0 =
        static_cast<int>(std::floor((it.getX() - half - grid.origin.x()) / cell + 1e-9));
    const int row0 =
        static_cast<int>(std::floor((it.getY() - half - grid.origin.y()) / cell + 1e-9));
    const int col1 =
        static_cast<int>(std::ceil((it.getX() + half - grid.origin.x()) / cell - 1e-9));
    const int row1 =
        static_cast<int>(std::ceil((it.getY() + half - grid.origin.y()) / cell - 1e-9));
    for (int row = std::max(0, row0); row < std::min(grid.height, row1); ++row) {
      for (int col = std::max(0, col0); col < std::min(grid.width, col1); ++col) {
        grid.data[static_cast<std::size_t>(row) * grid.width + col] = 0;
      }
    }
  }
  return grid;
}

}  // namespace adm::perception
