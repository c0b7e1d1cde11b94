#pragma once

#include <cstddef>
#include <unordered_map>
#include <vector>

#include <octomap/OcTree.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "adm/perception/detector.hpp"

namespace adm::perception {

/// The sensor model of the space the depth camera has seen (OctoMap's, with its defaults
/// where it has them).
struct SeenSpaceConfig {
  /// m, the voxel edge: a can's volume counts only the voxels it fills whole (a voxel it
  /// half fills is crossed by the rays that graze it), and a 0.066 m can fills 16 of 2 cm
  /// between 4 cm and its height, none of 3 cm.
  double resolution = 0.02;
  double max_range = 3.0;  ///< m: depth beyond it only clears space up to it
  double prob_hit = 0.7;   ///< OctoMap's defaults
  double prob_miss = 0.4;
  double clamp_min = 0.12;
  double clamp_max = 0.97;
  int pixel_stride = 4;  ///< a depth frame is ray cast at every stride-th pixel in u and v
};

/// What a volume's voxels show: how many there are, and how many have never been seen,
/// are occupied, or were last seen free before the time asked about.
struct VolumeEvidence {
  std::size_t voxels = 0;
  std::size_t unknown = 0;
  std::size_t occupied = 0;
  std::size_t stale = 0;
  /// The volume has been observed free, every voxel of it, since then.
  bool seenEmpty() const { return voxels > 0 && unknown == 0 && occupied == 0 && stale == 0; }
};

/// A stamped occupancy octree of what the depth camera saw: OctoMap's OcTree for the
/// occupancy (log-odds over every frame, so one bad frame does not undo several good ones),
/// and beside it, per voxel, the stamp of the last frame that observed it. OctoMap's
/// OcTreeStamped stamps nodes with the wall clock's seconds; here the frame's stamp counts.
/// Whether the voxel of edge `step` centred at `centre` lies whole inside the upright cylinder
/// of `radius` and `height` standing on `base`.
bool wholeVoxelInside(const Eigen::Vector3d& centre, double step, const Eigen::Vector3d& base,
                      double radius, double height);

class SeenSpace {
 public:
  explicit SeenSpace(const SeenSpaceConfig& config);

  /// Ray casts `points` (map frame) from `origin`: the voxels on each ray are observed free,
  /// the end voxel occupied (within max_range); every voxel it touches is stamped `stamp`.
  void insert(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& origin,
              double stamp);
  /// A depth frame (metres, 0 or non-finite: no return) from a camera at `map_from_camera`
  /// (optical frame) at `stamp`, at every pixel_stride-th pixel.
  void insertDepth(const cv::Mat& depth_m, const CameraModel& camera,
                   const Eigen::Isometry3d& map_from_camera, double stamp);

  /// The evidence over the voxels that lie whole inside an upright cylinder (map frame) of
  /// `radius` and `height` standing on `base`, against `since`. Start it above the floor's
  /// voxel: the floor's own hits make that layer occupied.
  VolumeEvidence cylinder(const Eigen::Vector3d& base, double radius, double height,
                          double since) const;

  /// The centres of the occupied leaves (for rviz).
  std::vector<Eigen::Vector3d> occupiedCentres() const;
  const octomap::OcTree& tree() const { return tree_; }
  double resolution() const { return tree_.getResolution(); }

 private:
  SeenSpaceConfig config_;
  octomap::OcTree tree_;
  std::unordered_map<octomap::OcTreeKey, double, octomap::OcTreeKey::KeyHash> last_seen_;
};

}  // namespace adm::perception
