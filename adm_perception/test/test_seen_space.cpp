// SeenSpace: the depth camera's stamped occupancy octree, on hand-worked scenes. The can's
// volume is the one onboard_detector would ask about: radius 0.033 m, from z 0.03 (above the
// floor's voxel) to the can's height 0.12, at (1.0, 0.0). Of the 2 cm voxels, those it fills
// whole are the columns x 0.99 and 1.01 by y -0.01 and 0.01 (centres 0.0141 m from the axis,
// corners 0.0283 <= 0.033; the next column's centre is 0.03 away) in the layers [0.04, 0.06]
// .. [0.10, 0.12] ([0.02, 0.04] starts below 0.03): 4 x 4 = 16 voxels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "adm/perception/seen_space.hpp"

namespace adm::perception {
namespace {

const Eigen::Vector3d kCanBase(1.0, 0.0, 0.03);
constexpr double kRadius = 0.033;
constexpr double kHeight = 0.09;
const Eigen::Vector3d kEye(0.0, 0.0, 0.5);

SeenSpaceConfig config() {
  SeenSpaceConfig c;
  c.rays_per_frame = 0;  // every pixel
  return c;
}

/// Floor points (z = 0) at x 1.0..1.6 and y in [y_from, y_to], 4 mm apart: seen from kEye,
/// their rays cross x = 1.0 between z 0.03 and 0.12 for x_end = 1 / (1 - 2 z), 1.06..1.32.
std::vector<Eigen::Vector3d> floorBehindTheCan(double y_from, double y_to) {
  std::vector<Eigen::Vector3d> points;
  for (double x = 1.0; x <= 1.6; x += 0.004) {
    for (double y = y_from; y <= y_to; y += 0.004) points.emplace_back(x, y, 0.0);
  }
  return points;
}

/// The can's own surface: a point in each of the 16 voxels (their centres).
std::vector<Eigen::Vector3d> theCansVoxels() {
  std::vector<Eigen::Vector3d> points;
  for (double x : {0.99, 1.01}) {
    for (double y : {-0.01, 0.01}) {
      for (double z : {0.05, 0.07, 0.09, 0.11}) points.emplace_back(x, y, z);
    }
  }
  return points;
}

TEST(SeenSpace, WholeVoxelsInsideACylinderByHand) {
  const Eigen::Vector3d base(1.0, 0.0, 0.03);
  // Centre 0.0141 from the axis, plus half a diagonal 0.0141: 0.0283 <= 0.033.
  EXPECT_TRUE(wholeVoxelInside({0.99, 0.01, 0.05}, 0.02, base, 0.033, 0.09));
  // 0.0316 + 0.0141 = 0.0458: the can half fills it.
  EXPECT_FALSE(wholeVoxelInside({0.97, 0.01, 0.05}, 0.02, base, 0.033, 0.09));
  EXPECT_FALSE(wholeVoxelInside({0.99, 0.01, 0.03}, 0.02, base, 0.033, 0.09));  // from 0.02
  EXPECT_TRUE(wholeVoxelInside({0.99, 0.01, 0.11}, 0.02, base, 0.033, 0.09));   // to 0.12
  EXPECT_FALSE(wholeVoxelInside({0.99, 0.01, 0.13}, 0.02, base, 0.033, 0.09));
  // 3 cm voxels: the nearest centre, 0.016 from the axis, plus 0.0212 is 0.037.
  EXPECT_FALSE(wholeVoxelInside({1.005, 0.015, 0.045}, 0.03, base, 0.033, 0.09));
}

TEST(SeenSpace, TheCansVolumeIsSixteenVoxels) {
  const SeenSpace space(config());
  const VolumeEvidence nothing = space.cylinder(kCanBase, kRadius, kHeight, 0.0);
  EXPECT_EQ(nothing.voxels, 16u);
  EXPECT_EQ(nothing.unknown, 16u);  // never seen
  EXPECT_FALSE(nothing.seenEmpty());
}

TEST(SeenSpace, AContainersVolumeStartsAboveTheFloorsVoxel) {
  // A can 0.12 m high whose centroid memory holds at (1.0, 0.0, 0.06), or an aerial report
  // of it on the floor (z 0): both ask about the volume from 0 + 1.5 x 0.02 = 0.03 to 0.12.
  SeenSpace space(config());
  space.insert(floorBehindTheCan(-0.1, 0.1), kEye, 1.0);
  for (const double z : {0.06, 0.0}) {
    const VolumeEvidence e = containerVolume(space, {1.0, 0.0, z}, kRadius, 0.12, 0.5);
    EXPECT_EQ(e.voxels, 16u);
    EXPECT_TRUE(e.seenEmpty());
  }
  EXPECT_EQ(containerVolume(space, {1.0, 0.0, 0.06}, kRadius, 0.12, 1.5).stale, 16u);
}

TEST(SeenSpace, ACanSeenOnlyInHalvesOverTwoFramesIsJudged) {
  SeenSpace space(config());
  // Frame 1 sees past the can's y < 0 half only (a ray to a floor point of y < 0 stays at
  // y < 0): the y = +0.01 columns stay unknown.
  space.insert(floorBehindTheCan(-0.1, -0.002), kEye, 1.0);
  const VolumeEvidence half = space.cylinder(kCanBase, kRadius, kHeight, 0.0);
  EXPECT_EQ(half.unknown, 8u);
  EXPECT_EQ(half.occupied, 0u);
  EXPECT_FALSE(half.seenEmpty());
  // Frame 2 sees past the other half: together they cover it, and it is judged empty.
  space.insert(floorBehindTheCan(0.002, 0.1), kEye, 2.0);
  EXPECT_TRUE(space.cylinder(kCanBase, kRadius, kHeight, 0.0).seenEmpty());
  // Not since 1.5, though: half of it was last seen at 1.0.
  EXPECT_EQ(space.cylinder(kCanBase, kRadius, kHeight, 1.5).stale, 8u);
}

TEST(SeenSpace, OneFrameOfNoiseDoesNotEmptyWhatOtherFramesSawOccupied) {
  SeenSpace space(config());
  for (double t : {1.0, 2.0, 3.0}) space.insert(theCansVoxels(), kEye, t);
  // One frame that sees through it, as a glint would: log-odds 3 x 0.8473 - 0.4055 = 2.136,
  // p = 0.894, still occupied.
  space.insert(floorBehindTheCan(-0.1, 0.1), kEye, 4.0);
  const VolumeEvidence after = space.cylinder(kCanBase, kRadius, kHeight, 3.5);
  EXPECT_EQ(after.occupied, 16u);
  EXPECT_FALSE(after.seenEmpty());
  // Its rays reach the floor at x 1.25..1.34, y 0..0.027: inside the frame's floor.
  const octomap::OcTreeNode* node = space.tree().search(1.01, 0.01, 0.11);
  ASSERT_NE(node, nullptr);
  EXPECT_NEAR(node->getOccupancy(), 0.894, 1e-3);
}

/// A camera 1 m above (1.0, 0.0) looking straight down: its optical x is map -y, y is -x.
Eigen::Isometry3d lookingDown() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(-1, 0, 0);
  R.col(2) = Eigen::Vector3d(0, 0, -1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(1.0, 0.0, 1.0);
  return T;
}

TEST(SeenSpace, ACanThatDepthHitsIsNeverJudgedAbsentWhateverSegmentationSaw) {
  // 64 x 64 pixels at fx 500: 2 mm a pixel on the floor 1 m below, x 0.936..1.064.
  const CameraModel camera{500.0, 500.0, 32.0, 32.0, 64, 64};
  SeenSpace space(config());
  const cv::Mat floor(64, 64, CV_32FC1, cv::Scalar(1.0F));
  space.insertDepth(floor, camera, lookingDown(), 1.0);
  EXPECT_TRUE(space.cylinder(kCanBase, kRadius, kHeight, 0.0).seenEmpty());
  EXPECT_EQ(space.cylinder(kCanBase, kRadius, kHeight, 0.5).stale, 0u);
  // Then a can stands there: the depth reads its top, 0.875 m, within its radius. The rays
  // end at z 0.125, in the layer above the volume, and never see the volume below again; a
  // ray that misses the top passes the volume's columns (0.0283 from the axis) at 0.036 or
  // more. So it is not observed free after 5 s, and the can is not absent, whether or not
  // segmentation found it.
  cv::Mat with_can = floor.clone();
  for (int v = 0; v < 64; ++v) {
    for (int u = 0; u < 64; ++u) {
      const Eigen::Vector3d ray((u - 32.0) / 500.0, (v - 32.0) / 500.0, 1.0);
      if (ray.head<2>().norm() * 0.875 <= kRadius) with_can.at<float>(v, u) = 0.875F;
    }
  }
  space.insertDepth(with_can, camera, lookingDown(), 6.0);
  const VolumeEvidence seen = space.cylinder(kCanBase, kRadius, kHeight, 5.0);
  EXPECT_FALSE(seen.seenEmpty());
  EXPECT_EQ(seen.occupied, 0u);
  EXPECT_EQ(seen.stale, 16u);  // last seen free at 1 s, before the can came
  // Above the floor's voxel only the can's top is occupied: its hits at z 0.125 lie in the
  // voxel [0.12, 0.14], centre 0.13.
  const auto above_floor = space.occupiedCentres(0.03, 1.0);
  ASSERT_FALSE(above_floor.empty());
  for (const auto& c : above_floor) EXPECT_NEAR(c.z(), 0.13, 1e-6);
  EXPECT_GT(space.occupiedCentres(0.0, 0.02).size(), above_floor.size());  // the floor
}

TEST(SeenSpace, ReturnsOnTheRobotsFootprintAreNotPutIn) {
  // The floor 1 m below the camera, x 0.936..1.064: with the robot's footprint a disc of
  // 0.05 m about (1.0, 0.0), the returns within it are the robot: the can's volume there is
  // never seen; a footprint elsewhere leaves it seen empty.
  const CameraModel camera{500.0, 500.0, 32.0, 32.0, 64, 64};
  const cv::Mat floor(64, 64, CV_32FC1, cv::Scalar(1.0F));
  SeenSpace space(config());
  space.insertDepth(floor, camera, lookingDown(), 1.0, {Footprint{{1.0, 0.0}, 0.05}});
  EXPECT_EQ(space.cylinder(kCanBase, kRadius, kHeight, 0.0).unknown, 16u);
  space.insertDepth(floor, camera, lookingDown(), 2.0, {Footprint{{3.0, 0.0}, 0.25}});
  EXPECT_TRUE(space.cylinder(kCanBase, kRadius, kHeight, 0.0).seenEmpty());
}

TEST(SeenSpace, ThePixelStrideGivesAboutTheRaysAsked) {
  EXPECT_EQ(pixelStride(424, 240, 6400), 4);  // sqrt(101760 / 6400) = 3.99
  EXPECT_EQ(pixelStride(640, 360, 6400), 6);  // sqrt(230400 / 6400) = 6
  EXPECT_EQ(pixelStride(640, 480, 6400), 7);  // 6.93
  EXPECT_EQ(pixelStride(64, 64, 0), 1);
  EXPECT_EQ(pixelStride(64, 64, 100000), 1);  // never below every pixel
}

TEST(SeenSpace, NothingAboveMaxHeightIsKept) {
  // The camera 1 m above the floor: its rays cross the air from 1.0 down, but only the
  // voxels up to max_height (0.3 m here) go into the tree; the can's volume below is seen.
  SeenSpaceConfig low = config();
  low.max_height = 0.3;
  const CameraModel camera{500.0, 500.0, 32.0, 32.0, 64, 64};
  SeenSpace space(low);
  space.insertDepth(cv::Mat(64, 64, CV_32FC1, cv::Scalar(1.0F)), camera, lookingDown(), 1.0);
  EXPECT_EQ(space.tree().search(1.0, 0.0, 0.61), nullptr);
  EXPECT_EQ(space.tree().search(1.0, 0.0, 0.33), nullptr);
  EXPECT_NE(space.tree().search(1.0, 0.0, 0.25), nullptr);
  EXPECT_TRUE(space.cylinder(kCanBase, kRadius, kHeight, 0.0).seenEmpty());
}

TEST(SeenSpace, NoReturnClearsNothingAndBeyondMaxRangeOnlyClears) {
  SeenSpaceConfig short_range = config();
  short_range.max_range = 0.8;
  const CameraModel camera{500.0, 500.0, 32.0, 32.0, 64, 64};
  SeenSpace space(short_range);
  space.insertDepth(cv::Mat(64, 64, CV_32FC1, cv::Scalar(0.0F)), camera, lookingDown(), 1.0);
  EXPECT_EQ(space.tree().size(), 0u);  // 0: the camera had no return there
  // The floor 1 m away is past the range: the rays clear 0.8 m, down to z 0.2, and mark
  // nothing occupied; the can's volume (below 0.12) stays unknown.
  space.insertDepth(cv::Mat(64, 64, CV_32FC1, cv::Scalar(1.0F)), camera, lookingDown(), 2.0);
  EXPECT_TRUE(space.occupiedCentres(-1.0, 2.0).empty());
  EXPECT_EQ(space.cylinder(kCanBase, kRadius, kHeight, 0.0).unknown, 16u);
}

/// The grid's value at a map point, -1 outside it.
int cellAt(const FloorGrid& grid, double x, double y) {
  const int col = static_cast<int>(std::floor((x - grid.origin.x()) / grid.cell));
  const int row = static_cast<int>(std::floor((y - grid.origin.y()) / grid.cell));
  if (col < 0 || row < 0 || col >= grid.width || row >= grid.height) return -1;
  return grid.data[static_cast<std::size_t>(row) * grid.width + col];
}

TEST(SeenSpace, WhatLiesBelowTheLidarsPlaneIsAnObstacleOnTheFloorGrid) {
  SeenSpace space(config());
  for (double t : {1.0, 2.0, 3.0}) space.insert(theCansVoxels(), kEye, t);
  space.insert(floorBehindTheCan(-0.1, 0.1), kEye, 4.0);
  // Between 0.03 m and the JetRover's LiDAR at 0.157 m, in 5 cm cells: the can's voxels at
  // x 0.99, 1.01 and y -0.01, 0.01 fall in 2 x 2 cells; the floor's (centres at z 0.01) in
  // none, and a cell of floor only is free, not unknown.
  const FloorGrid grid = lowObstacles(space, seenBox(space, 0.05), 0.03, 0.157);
  EXPECT_EQ(std::count(grid.data.begin(), grid.data.end(), 100), 4);
  for (const double x : {0.97, 1.03}) {
    for (const double y : {-0.03, 0.03}) EXPECT_EQ(cellAt(grid, x, y), 100) << x << ", " << y;
  }
  EXPECT_EQ(cellAt(grid, 1.3, 0.0), 0);
  EXPECT_EQ(cellAt(grid, 1.07, 0.0), 0);
  // Only above the can's top voxel (centre 0.11): nothing.
  const FloorGrid above = lowObstacles(space, seenBox(space, 0.05), 0.13, 0.157);
  EXPECT_EQ(std::count(above.data.begin(), above.data.end(), 100), 0);
  EXPECT_TRUE(lowObstacles(SeenSpace(config()), seenBox(SeenSpace(config()), 0.05), 0.03, 0.157)
                  .data.empty());
  // On the cells of another grid (a LiDAR map's: 0.1 m from (0.5, -0.5), 10 x 10): the can's
  // voxels all fall in the cell x 0.9-1.0 .. 1.0-1.1 by y -0.1-0 .. 0-0.1, four cells.
  FloorGrid map;
  map.origin = Eigen::Vector2d(0.5, -0.5);
  map.cell = 0.1;
  map.width = map.height = 10;
  const FloorGrid on_map = lowObstacles(space, map, 0.03, 0.157);
  EXPECT_EQ(on_map.data.size(), 100u);
  EXPECT_EQ(std::count(on_map.data.begin(), on_map.data.end(), 100), 4);
  EXPECT_EQ(cellAt(on_map, 0.95, -0.05), 100);
  EXPECT_EQ(cellAt(on_map, 1.05, 0.05), 100);
}

TEST(SeenSpace, TheFloorIsSeenWhereARayReachedItOrSomethingOnItWasHit) {
  SeenSpace space(config());
  // On the cells of a grid 0.1 m from (0.5, -0.5), 10 x 10, with the band 0.05 m:
  // - straight down onto the floor at (1.005, 0.005): the column's free voxels and the floor's
  //   hit (voxel centre (1.01, 0.01, 0.01)) all fall in the cell x 1.0-1.1, y 0-0.1;
  // - across the arena at z 0.205, from x 0.505 to a hit at x 0.905 (y 0.355): free voxels
  //   above the band prove nothing below; the hit (centre (0.91, 0.35, 0.21)) is a thing
  //   that was seen, in the cell x 0.9-1.0, y 0.3-0.4;
  // - across at z 0.035, from x 0.505 to a hit at x 0.805 (y -0.245): free voxels 0.51 .. 0.79
  //   and the hit at 0.81, all in the band, in the cells x 0.5-0.6 .. 0.8-0.9 of row y -0.3--0.2.
  space.insert({Eigen::Vector3d(1.005, 0.005, 0.0)}, Eigen::Vector3d(1.005, 0.005, 0.25), 1.0);
  space.insert({Eigen::Vector3d(0.905, 0.355, 0.205)}, Eigen::Vector3d(0.505, 0.355, 0.205), 1.0);
  space.insert({Eigen::Vector3d(0.805, -0.245, 0.035)}, Eigen::Vector3d(0.505, -0.245, 0.035), 1.0);
  FloorGrid map;
  map.origin = Eigen::Vector2d(0.5, -0.5);
  map.cell = 0.1;
  map.width = map.height = 10;
  const FloorGrid seen = floorSeen(space, map, 0.05);
  ASSERT_EQ(seen.data.size(), 100u);
  EXPECT_EQ(std::count(seen.data.begin(), seen.data.end(), 0), 6);
  EXPECT_EQ(std::count(seen.data.begin(), seen.data.end(), -1), 94);
  EXPECT_EQ(cellAt(seen, 1.05, 0.05), 0);
  EXPECT_EQ(cellAt(seen, 0.95, 0.35), 0);
  EXPECT_EQ(cellAt(seen, 0.65, 0.35), -1);  // under the ray at 0.2 m
  for (const double x : {0.55, 0.65, 0.75, 0.85}) EXPECT_EQ(cellAt(seen, x, -0.25), 0) << x;
  // Nothing seen: the whole grid is unknown.
  const FloorGrid none = floorSeen(SeenSpace(config()), map, 0.05);
  EXPECT_EQ(std::count(none.data.begin(), none.data.end(), -1), 100);
}

}  // namespace
}  // namespace adm::perception
