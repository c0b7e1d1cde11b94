#pragma once

#include <cstddef>
#include <cstdint>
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
  /// About this many rays a frame, whatever the camera's size (pixelStride); 0: every pixel.
  int rays_per_frame = 6400;
  /// m: no voxel above it is kept. What the tree is for (a can's volume, what lies below the
  /// LiDAR's plane) is lower, and the free air above would be most of the tree.
  double max_height = 0.3;
};

/// Where the robot is in the map at a frame's stamp, as a disc in x and y: its base, or its
/// gripper and what it holds.
struct Footprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  bool covers(const Eigen::Vector3d& p) const { return (p.head<2>() - centre).norm() < radius; }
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

/// The stride in u and v at which a `width` x `height` frame gives about `rays` rays (1, every
/// pixel, for rays 0): 424 x 240 for 6400 rays, every 4th pixel; 640 x 360, every 6th.
int pixelStride(int width, int height, int rays);

/// Whether the voxel of edge `step` centred at `centre` lies whole inside the upright cylinder
/// of `radius` and `height` standing on `base`.
bool wholeVoxelInside(const Eigen::Vector3d& centre, double step, const Eigen::Vector3d& base,
                      double radius, double height);

/// A stamped occupancy octree of what the depth camera saw: OctoMap's OcTree for the
/// occupancy (log-odds over every frame, so one bad frame does not undo several good ones),
/// and beside it, per voxel, the stamp of the last frame that observed it. OctoMap's
/// OcTreeStamped stamps nodes with the wall clock's seconds; here the frame's stamp counts.
class SeenSpace {
 public:
  explicit SeenSpace(const SeenSpaceConfig& config);

  /// Ray casts `points` (map frame) from `origin`: the voxels on each ray are observed free,
  /// the end voxel occupied (within max_range); every voxel it touches is stamped `stamp`.
  void insert(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& origin,
              double stamp);
  /// A depth frame (metres, 0 or non-finite: no return) from a camera at `map_from_camera`
  /// (optical frame) at `stamp`, at every pixelStride-th pixel. Returns within a disc of
  /// `robot` are the robot itself, not put in.
  void insertDepth(const cv::Mat& depth_m, const CameraModel& camera,
                   const Eigen::Isometry3d& map_from_camera, double stamp,
                   const std::vector<Footprint>& robot = {});

  /// The evidence over the voxels that lie whole inside an upright cylinder (map frame) of
  /// `radius` and `height` standing on `base`, against `since`. Start it above the floor's
  /// voxel: the floor's own hits make that layer occupied.
  VolumeEvidence cylinder(const Eigen::Vector3d& base, double radius, double height,
                          double since) const;

  /// Forgets everything seen.
  void clear() {
    tree_.clear();
    last_seen_.clear();
  }

  /// The centres of the occupied leaves with z in [z_from, z_to] (for rviz: above the floor).
  std::vector<Eigen::Vector3d> occupiedCentres(double z_from, double z_to) const;
  const octomap::OcTree& tree() const { return tree_; }
  double resolution() const { return tree_.getResolution(); }

 private:
  SeenSpaceConfig config_;
  octomap::OcTree tree_;
  std::unordered_map<octomap::OcTreeKey, double, octomap::OcTreeKey::KeyHash> last_seen_;
};

/// A floor grid in the map frame, as nav_msgs/OccupancyGrid lays it out: row-major from
/// `origin` (the corner of cell 0), `cell` metres a cell.
struct FloorGrid {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell = 0.05;
  int width = 0;
  int height = 0;
  std::vector<std::int8_t> data;  ///< 100 occupied, 0 free, -1 unknown (as each function says)
};

/// The grid of `cell` metres over the box of everything `space` has seen (no data).
FloorGrid seenBox(const SeenSpace& space, double cell);

/// What lies on the floor below the LiDAR's plane, on the cells of `grid` (its data is
/// replaced): 100 where an occupied voxel lies with its centre between `z_from` and `z_to`,
/// else 0, not unknown, so that a costmap's static layer can take the maximum of this grid
/// and the LiDAR's map of the same geometry.
FloorGrid lowObstacles(const SeenSpace& space, FloorGrid grid, double z_from, double z_to);

/// Where the camera has seen the floor, on the cells of `grid` (its data is replaced): 0 where
/// a voxel with its centre at most `floor_band` above the floor has been observed, free or
/// occupied (a ray that low would have hit anything standing or lying there), or where an
/// occupied voxel stands at any height (what stands there was seen); -1 where not. A ray
/// over a cell at a can's height proves nothing about what lies below it.
FloorGrid floorSeen(const SeenSpace& space, FloorGrid grid, double floor_band);

/// The evidence on the volume of a container of `radius` and `height` standing at `spot`
/// (map; z the height of its centroid, as memory's candidates carry it, or 0 for a report
/// on the floor), against `since`: from one and a half voxels above its base, since the
/// floor's own hits leave the voxel it lies in occupied, to its top.
VolumeEvidence containerVolume(const SeenSpace& space, const Eigen::Vector3d& spot, double radius,
                               double height, double since);

}  // namespace adm::perception
