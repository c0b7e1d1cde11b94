// Exploration toward the floor nobody saw, on hand-worked grids. The lookout scene: a 2 x 2 m
// map of 0.1 m cells from (0, 0), all free; the robot at (0.05, 1.05); four unknown cells
// x 1.6-1.8, y 1.0-1.2 (centres 1.65 and 1.75 by 1.05 and 1.15). The camera sees 0.3 to 1.0 m
// within 0.4 rad; lookouts every 0.5 m (cell centres 0.05, 0.55, 1.05, 1.55), 8 headings.
#include <gtest/gtest.h>

#include <cmath>

#include "adm/planner/exploration.hpp"

namespace adm::planner {
namespace {

FloorMap freeMap(int width, int height, double resolution) {
  FloorMap map;
  map.resolution = resolution;
  map.width = width;
  map.height = height;
  map.data.assign(static_cast<std::size_t>(width * height), 0);
  return map;
}

LookoutConfig sceneConfig() {
  LookoutConfig c;
  c.footprint_radius = 0.05;  // the cell itself
  c.view_near = 0.3;
  c.view_far = 1.0;
  c.half_fov = 0.4;
  c.headings = 8;
  c.candidate_step = 0.5;
  c.min_unknown_cells = 4;
  c.good_enough = 1.0;
  return c;
}

FloorMap sceneUnknown() {
  FloorMap unknown = freeMap(20, 20, 0.1);
  for (int row : {10, 11}) {
    for (int col : {16, 17}) unknown.data[static_cast<std::size_t>(row * 20 + col)] = -1;
  }
  return unknown;
}

const Eigen::Vector2d kRobot(0.05, 1.05);

TEST(Exploration, UnknownFloorIsFreeOnTheMapAndSeenByNobody) {
  FloorMap map = freeMap(2, 2, 1.0);
  map.data = {0, 100, 0, -1};  // free, occupied, free, never mapped
  FloorMap robot = freeMap(2, 2, 1.0);
  robot.data = {0, -1, -1, -1};  // the camera saw cell 0
  EXPECT_EQ(unknownFloor(map, robot, FloorMap{}).data, (std::vector<std::int8_t>{0, 0, -1, 0}));
  FloorMap drone = freeMap(2, 2, 1.0);
  drone.data = {-1, -1, 0, -1};  // the drone's footprint covered cell 2
  EXPECT_EQ(unknownFloor(map, robot, drone).data, (std::vector<std::int8_t>{0, 0, 0, 0}));
  // Off the camera's grid (1 x 1: only cell 0) is not seen.
  FloorMap small = freeMap(1, 1, 1.0);
  EXPECT_EQ(unknownFloor(map, small, FloorMap{}).data, (std::vector<std::int8_t>{0, 0, -1, 0}));
}

TEST(Exploration, TheRobotStandsWhereNeitherGridHasAnObstacle) {
  // /map: 2 x 1 cells of 1 m from (0, 0): (0.5, 0.5) holds 64, (1.5, 0.5) holds 65. The low
  // grid: one cell of 1 m from (0, 1), holding 100, over (0.5, 1.5) only.
  FloorMap map = freeMap(2, 1, 1.0);
  map.data = {64, 65};
  EXPECT_TRUE(isFree(64));
  EXPECT_FALSE(isFree(65));
  EXPECT_FALSE(isFree(-1));  // unknown is not seen open
  const FloorMap none;
  EXPECT_TRUE(standableAt(map, none, 0.5, 0.5));
  EXPECT_FALSE(standableAt(map, none, 1.5, 0.5));
  EXPECT_FALSE(standableAt(map, none, 2.5, 0.5));  // off the LiDAR's map: no place
  map.data = {-1, 0};
  EXPECT_TRUE(standableAt(map, none, 0.5, 0.5));  // unknown passes: SLAM maps start so
  FloorMap low = freeMap(1, 1, 1.0);
  low.origin = Eigen::Vector2d(0.0, 1.0);
  low.data = {100};
  FloorMap tall = freeMap(1, 2, 1.0);  // x 0-1, y 0-2: (0.5, 1.5) is on it
  EXPECT_FALSE(standableAt(tall, low, 0.5, 1.5));
  EXPECT_TRUE(standableAt(tall, low, 0.5, 0.5));   // off the low grid: not seen yet
  EXPECT_TRUE(standableAt(none, none, 7.0, 7.0));  // no grid at all
  // Merged for a lookout's footprint: the low obstacle's cell becomes 100 on the map.
  EXPECT_EQ(withLowObstacles(tall, low).data, (std::vector<std::int8_t>{0, 100}));
  EXPECT_EQ(withLowObstacles(tall, none).data, tall.data);
}

TEST(Exploration, InViewIsBetweenNearAndFarWithinTheHalfFieldOfView) {
  const LookoutConfig c = sceneConfig();
  const Pose2D east{0.0, 0.0, 0.0};
  EXPECT_TRUE(inView(east, {0.6, 0.0}, c));
  EXPECT_FALSE(inView(east, {0.2, 0.0}, c));              // nearer than 0.3
  EXPECT_FALSE(inView(east, {1.1, 0.0}, c));              // farther than 1.0
  EXPECT_TRUE(inView(east, {0.6, 0.25}, c));              // atan(0.25 / 0.6) = 0.395 rad
  EXPECT_FALSE(inView(east, {0.6, 0.26}, c));             // 0.409 rad
  EXPECT_TRUE(inView({0.0, 0.0, M_PI}, {-0.6, 0.0}, c));  // bearing pi against yaw pi
  // Across the cut at pi: bearing 3.0 and heading -3.0 are 2 pi - 6.0 = 0.283 rad apart.
  EXPECT_TRUE(withinFov(3.0, -3.0, c));
  EXPECT_FALSE(withinFov(2.7, -3.0, c));  // 0.583 rad
  EXPECT_TRUE(inRange(0.09, c));          // 0.3 m exactly
  EXPECT_FALSE(inRange(1.0001, c));
}

TEST(Exploration, TheNearestLookoutThatSeesTheMostUnknownFloor) {
  // Four lookouts see all four cells: (1.05, 1.05) facing 0 (path 1.0 m), (1.05, 0.55) at
  // 45 deg and (1.05, 1.55) at -45 deg (5 diagonal and 5 straight cells, 1.207 m), (1.55,
  // 0.55) at 90 deg (1.707 m). (1.55, 1.05) is nearer than 0.3 to two cells, and from x 0.55
  // and 0.05 the cells are farther than 1.0.
  const auto lookout = chooseLookout(freeMap(20, 20, 0.1), sceneUnknown(), kRobot, sceneConfig());
  ASSERT_TRUE(lookout.has_value());
  EXPECT_NEAR(lookout->pose.x, 1.05, 1e-9);
  EXPECT_NEAR(lookout->pose.y, 1.05, 1e-9);
  EXPECT_NEAR(lookout->pose.yaw, 0.0, 1e-9);
  EXPECT_EQ(lookout->unknown_cells, 4);
  EXPECT_NEAR(lookout->distance, 1.0, 1e-9);
}

TEST(Exploration, WhatALookoutSawIsNotLookedForAgain) {
  const FloorMap looked = lookedAt(sceneUnknown(), {{1.05, 1.05, 0.0}}, sceneConfig());
  EXPECT_EQ(std::count(looked.data.begin(), looked.data.end(), -1), 0);
  EXPECT_FALSE(chooseLookout(freeMap(20, 20, 0.1), looked, kRobot, sceneConfig()).has_value());
  // A lookout facing away leaves them unknown.
  const FloorMap away = lookedAt(sceneUnknown(), {{1.05, 1.05, M_PI}}, sceneConfig());
  EXPECT_EQ(std::count(away.data.begin(), away.data.end(), -1), 4);
}

TEST(Exploration, OnlyLookoutsTheRobotCanReachCount) {
  // A wall at x 0.5-0.6 (column 5): from x 0.05 nothing is in view.
  FloorMap walled = freeMap(20, 20, 0.1);
  for (int row = 0; row < 20; ++row) walled.data[static_cast<std::size_t>(row * 20 + 5)] = 100;
  EXPECT_FALSE(chooseLookout(walled, sceneUnknown(), kRobot, sceneConfig()).has_value());
  // A gap at y 0-0.1 (cell (5, 0)): 5 diagonal and 5 straight cells to it, 5 diagonal on to
  // (1.05, 0.55), 1.914 m; (1.05, 1.05) is 2.414 m away by the gap.
  walled.data[5] = 0;
  const auto lookout = chooseLookout(walled, sceneUnknown(), kRobot, sceneConfig());
  ASSERT_TRUE(lookout.has_value());
  EXPECT_NEAR(lookout->pose.x, 1.05, 1e-9);
  EXPECT_NEAR(lookout->pose.y, 0.55, 1e-9);
  EXPECT_NEAR(lookout->pose.yaw, M_PI / 4.0, 1e-9);
  EXPECT_NEAR(lookout->distance, 0.1 * (10.0 * std::sqrt(2.0) + 5.0), 1e-9);
}

TEST(Exploration, TooLittleUnknownFloorIsNotWorthTheDrive) {
  LookoutConfig c = sceneConfig();
  c.min_unknown_cells = 5;  // the scene has four
  EXPECT_FALSE(chooseLookout(freeMap(20, 20, 0.1), sceneUnknown(), kRobot, c).has_value());
  EXPECT_FALSE(
      chooseLookout(freeMap(20, 20, 0.1), sceneUnknown(), {5.0, 5.0}, sceneConfig()).has_value());
}

}  // namespace
}  // namespace adm::planner
