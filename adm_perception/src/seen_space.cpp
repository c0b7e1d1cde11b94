#include "adm/perception/seen_space.hpp"

#include <cmath>

namespace adm::perception {

SeenSpace::SeenSpace(const SeenSpaceConfig& config) : config_(config), tree_(config.resolution) {
  tree_.setProbHit(config.prob_hit);
  tree_.setProbMiss(config.prob_miss);
  tree_.setClampingThresMin(config.clamp_min);
  tree_.setClampingThresMax(config.clamp_max);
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
                            const Eigen::Isometry3d& map_from_camera, double stamp) {
  std::vector<Eigen::Vector3d> points;
  const int stride = std::max(1, config_.pixel_stride);
  for (int v = stride / 2; v < depth_m.rows; v += stride) {
    for (int u = stride / 2; u < depth_m.cols; u += stride) {
      const float z = depth_m.at<float>(v, u);
      if (!std::isfinite(z) || z <= 0.0F) continue;  // no return: nothing is known on the ray
      points.push_back(map_from_camera * backProject(u, v, z, camera));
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

std::vector<Eigen::Vector3d> SeenSpace::occupiedCentres() const {
  std::vector<Eigen::Vector3d> centres;
  for (auto it = tree_.begin_leafs(), end = tree_.end_leafs(); it != end; ++it) {
    if (tree_.isNodeOccupied(*it)) centres.emplace_back(it.getX(), it.getY(), it.getZ());
  }
  return centres;
}

}  // namespace adm::perception
