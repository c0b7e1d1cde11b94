#include <gtest/gtest.h>

#include <cmath>

#include "adm/manipulation/executor.hpp"

namespace adm::manipulation {
namespace {

memory::StaticMemory statics() {
  return memory::StaticMemory(
      {"red_can"}, {{"bin_red", Eigen::Vector3d(3, 1, 0), 0.5, {"red_can"}, {0.31, 0.25}}});
}

// What each skill runs, from the shipped config/skills.yaml.
const SkillRoutes& routes() {
  static const SkillRoutes shipped =
      skillRoutes(planner::loadSkillProfiles(std::string(ADM_CONFIG_DIR) + "/skills.yaml"));
  return shipped;
}

planner::MemoryRecord record() {
  planner::MemoryRecord r;
  r.id = 4;
  r.class_name = "red_can";
  r.position = Eigen::Vector3d(1, 2, 0);
  return r;
}

TEST(ResolveStep, FillsTargetsFromMemoryAndStaticMemory) {
  const Resolution r =
      resolveStep({"navigate", 4, "", std::nullopt}, {record()}, statics(), routes());
  ASSERT_TRUE(r.request) << r.error;
  EXPECT_EQ(r.request->entity_position, Eigen::Vector3d(1, 2, 0));
  const Resolution d =
      resolveStep({"deliver", 0, "bin_red", std::nullopt}, {record()}, statics(), routes());
  ASSERT_TRUE(d.request);
  EXPECT_DOUBLE_EQ(d.request->station_yaw, 0.5);
  EXPECT_EQ(d.request->station_size, Eigen::Vector2d(0.31, 0.25));  // for placeDistance
}

TEST(ResolveStep, RefusesWhatCannotRun) {
  EXPECT_EQ(resolveStep({"dance", 4, "", std::nullopt}, {record()}, statics(), routes()).error,
            "unknown skill 'dance'");
  EXPECT_EQ(resolveStep({"grasp", 9, "", std::nullopt}, {record()}, statics(), routes()).error,
            "entity 9 is not in memory");
  EXPECT_EQ(resolveStep({"deliver", 0, "bin_x", std::nullopt}, {}, statics(), routes()).error,
            "station 'bin_x' does not exist");
  EXPECT_EQ(resolveStep({"grasp", 0, "", std::nullopt}, {}, statics(), routes()).error,
            "grasp needs an entity");
  EXPECT_EQ(resolveStep({"navigate", 0, "", std::nullopt}, {}, statics(), routes()).error,
            "navigate needs a target");
}

TEST(StandoffPose, StopsShortOnTheLineFacingTheTarget) {
  // robot (0,0), target (3,4): 5 m away; 0.5 m short is (3,4) - (0.6,0.8) * 0.5 = (2.7, 3.6)
  const planner::Pose2D p = standoffPose(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 4, 0), 0.5);
  EXPECT_NEAR(p.x, 2.7, 1e-12);
  EXPECT_NEAR(p.y, 3.6, 1e-12);
  EXPECT_NEAR(p.yaw, std::atan2(4.0, 3.0), 1e-12);
  // 0.3 m from the target with a 0.5 m standoff: back off to x = 0.3 - 0.5 = -0.2, facing it.
  const planner::Pose2D back =
      standoffPose(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.3, 0, 0), 0.5);
  EXPECT_DOUBLE_EQ(back.x, -0.2);
  EXPECT_DOUBLE_EQ(back.yaw, 0.0);
}

TEST(LevelGraspIk, ReproducesTheTwinsPosesByHand) {
  // The twin's arm (ArmGeometry's defaults). Grasp point (0.35, 0, 0.06): the wrist is at
  // a = 0.35 - 0.10 - 0.08 = 0.17 ahead of and b = 0.06 - 0.16 = -0.10 below the shoulder;
  // cos(elbow) = (0.17^2 + 0.10^2 - 2 * 0.13^2) / (2 * 0.13^2) = 0.0051 / 0.0338 = 0.1509,
  // elbow 1.4193; shoulder = atan2(0.17, -0.10) - atan2(0.13 sin e, 0.13 + 0.13 cos e)
  // = 2.1025 - 0.7097 = 1.3929; wrist = pi/2 - 1.3929 - 1.4193 = -1.2414.
  const ArmGeometry arm;
  auto near = [](const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-4) << i;
  };
  near(*levelGraspIk({0.35, 0.0, 0.06}, arm), {0.0, 1.3929, 1.4193, -1.2414, 0.0});
  near(*levelGraspIk({0.33, 0.0, 0.14}, arm), {0.0, 0.7538, 1.8992, -1.0821, 0.0});  // pre-grasp
  near(*levelGraspIk({0.42, 0.0, 0.15}, arm), {0.0, 1.2197, 0.7854, -0.4343, 0.0});
  // place_distance 0.38 ahead: wrist (0.20, -0.01) from the shoulder, cos elbow = (0.0401 - 0.0338)
  // / 0.0338 = 0.1864, elbow 1.3834; shoulder atan2(0.20, -0.01) - elbow / 2 = 0.9291.
  near(*levelGraspIk({0.38, 0.0, 0.15}, arm), {0.0, 0.9291, 1.3834, -0.7417, 0.0});
  // 5 cm to the left: joint1 turns atan2(0.05, 0.25) = 0.1974 and the plane's reach grows
  // to hypot(0.25, 0.05) = 0.2550.
  near(*levelGraspIk({0.35, 0.05, 0.06}, arm), {0.1974, 1.4061, 1.3680, -1.2033, 0.0});
  EXPECT_FALSE(levelGraspIk({0.60, 0.0, 0.06}, arm));  // the wrist 0.42 away: beyond 0.26
  EXPECT_FALSE(levelGraspIk({0.10, 0.0, 0.80}, arm));  // straight up, too far
}

TEST(LevelGraspIk, SolvesTheJetroversArmChainOnHandWorkedPoses) {
  // The stock JetRover's chain (Hiwonder's arm.urdf.xacro, ../shared/JETROVER.md), as
  // config/jetrover/executor.yaml gives it: joint1 0.02513 ahead of base_link, the shoulder
  // (joint2) 0.11609 + 0.07740 + 0.03386 = 0.22735 above the floor, links 0.12942 and
  // 0.12944, the grasp point 0.05448 + 0.08 = 0.13448 beyond joint4.
  const ArmGeometry arm{0.02513, 0.22735, 0.12942, 0.12944, 0.13448, 2.09};
  auto near = [](const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-4) << i;
  };
  // Upper arm straight up, forearm level: the grasp point is upper above the shoulder and
  // fore + reach ahead of it, at (0.02513 + 0.12944 + 0.13448, 0, 0.22735 + 0.12942).
  near(*levelGraspIk({0.28905, 0.0, 0.35677}, arm), {0.0, 0.0, M_PI / 2, 0.0, 0.0});
  // The same pose turned 30 degrees left: 0.26392 from joint1's axis at yaw pi/6.
  near(*levelGraspIk({0.02513 + 0.26392 * std::cos(M_PI / 6), 0.26392 * 0.5, 0.35677}, arm),
       {M_PI / 6, 0.0, M_PI / 2, 0.0, 0.0});
  // Pointing down from there: the wrist turns a further quarter and the grasp point hangs
  // reach below joint4, at (0.02513 + 0.12944, 0, 0.35677 - 0.13448).
  near(*topGraspIk({0.15457, 0.0, 0.22229}, 0.0, arm), {0.0, 0.0, M_PI / 2, M_PI / 2, 0.0});
  // A can's centre on the floor 0.60 m ahead: the wrist 0.44 from the shoulder, beyond the
  // 0.25886 that upper + fore reach.
  EXPECT_FALSE(levelGraspIk({0.60, 0.0, 0.06}, arm));
}

TEST(TopGraspIk, PointsTheGripperDownAndClosesAcrossTheAxis) {
  // A can lying 0.35 m ahead, its centre 0.035 m up: the wrist pitch joint 0.08 straight above,
  // a = 0.25 ahead of and b = 0.035 + 0.08 - 0.16 = -0.045 below the shoulder;
  // cos(elbow) = (0.0625 + 0.002025 - 0.0338) / 0.0338 = 0.9090, elbow 0.4299;
  // shoulder = atan2(0.25, -0.045) - elbow / 2 = 1.7488 - 0.2149 = 1.5340;
  // wrist = pi - 1.5340 - 0.4299 = 1.1778.
  const ArmGeometry arm;
  auto near = [](const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-4) << i;
  };
  // The axis pointing at the robot: the fingers, across the arm's plane, already close across it.
  near(*topGraspIk({0.35, 0.0, 0.035}, 0.0, arm), {0.0, 1.5340, 0.4299, 1.1778, 0.0});
  // An axis at yaw 0.3 rolls the wrist by 0 - 0.3; one across the arm's plane by a quarter
  // turn (-pi/2 and pi/2 are one roll for an axis; pi/2 is kept).
  EXPECT_NEAR((*topGraspIk({0.35, 0.0, 0.035}, 0.3, arm))[4], -0.3, 1e-9);
  EXPECT_NEAR((*topGraspIk({0.35, 0.0, 0.035}, M_PI / 2, arm))[4], M_PI / 2, 1e-9);
  // An axis at yaw pi - 0.3 is the axis at -0.3.
  EXPECT_NEAR((*topGraspIk({0.35, 0.0, 0.035}, M_PI - 0.3, arm))[4], 0.3, 1e-9);
  // 8 cm above (the pre-grasp): b = 0.035, cos(elbow) = (0.0625 + 0.001225 - 0.0338) / 0.0338
  // = 0.8854, elbow 0.4835; shoulder = atan2(0.25, 0.035) - 0.2418 = 1.1899; wrist 1.4681.
  near(*topGraspIk({0.35, 0.0, 0.115}, 0.0, arm), {0.0, 1.1899, 0.4835, 1.4681, 0.0});
  EXPECT_FALSE(topGraspIk({0.40, 0.0, 0.035}, 0.0, arm));  // the wrist 0.30 + away: beyond 0.26
}

TEST(LyingAxisYaw, ReadsTheAxisFromThePosesZ) {
  EXPECT_FALSE(lyingAxisYaw(Eigen::Quaterniond::Identity()));  // standing
  // Tipped 30 degrees: still nearer vertical.
  EXPECT_FALSE(lyingAxisYaw(Eigen::Quaterniond(Eigen::AngleAxisd(0.52, Eigen::Vector3d::UnitY()))));
  // Tipped a quarter turn about y, the axis lies along x; then turned 1.0 about z.
  const Eigen::Quaterniond lying(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  ASSERT_TRUE(lyingAxisYaw(lying));
  EXPECT_NEAR(*lyingAxisYaw(lying), 1.0, 1e-9);
}

TEST(AveragedLyingAxis, MeansAxesWithoutAHeadWhenMostLie) {
  // Axes at 0.1 and pi - 0.1 are the axes at +-0.1: their mean is 0, not pi / 2.
  const std::vector<std::vector<BaseDetection>> frames = {
      {{"red_can", {0.35, 0.0}, 0.1}, {"red_can", {0.35, 0.40}}},
      {{"red_can", {0.36, 0.0}, M_PI - 0.1}},
      {{"red_can", {0.35, 0.01}}, {"blue_can", {0.35, 0.0}, 1.0}}};
  const auto axis = averagedLyingAxis(frames, "red_can", {0.35, 0.0}, 0.05);
  ASSERT_TRUE(axis);
  EXPECT_NEAR(std::remainder(*axis, M_PI), 0.0, 1e-9);
  // One lying of the two red detections near the target is not most of them.
  EXPECT_FALSE(averagedLyingAxis({frames[0], frames[2]}, "red_can", {0.35, 0.0}, 0.05));
  EXPECT_FALSE(averagedLyingAxis({}, "red_can", {0.35, 0.0}, 0.05));
}

TEST(AveragedTarget, MeansTheRequestedCanOverFrames) {
  // Three frames of a red can seen at x 0.34, 0.36, 0.35 (y 0.01, -0.01, 0.0), with a blue
  // can beside it and, in the first frame, another red can 0.3 m away: the mean is
  // (0.35, 0.0); the far red can and the blue one are left out.
  const std::vector<std::vector<BaseDetection>> frames = {
      {{"red_can", {0.34, 0.01}}, {"red_can", {0.35, 0.30}}, {"blue_can", {0.35, 0.05}}},
      {{"red_can", {0.36, -0.01}}},
      {{"blue_can", {0.35, 0.05}}, {"red_can", {0.35, 0.0}}}};
  const auto target = averagedTarget(frames, "red_can", 0.05);
  ASSERT_TRUE(target);
  EXPECT_NEAR(target->x(), 0.35, 1e-12);
  EXPECT_NEAR(target->y(), 0.0, 1e-12);
  EXPECT_FALSE(averagedTarget({frames[1]}, "blue_can", 0.05));  // not in the last frame
  EXPECT_FALSE(averagedTarget({}, "red_can", 0.05));
}

TEST(PlaceSlot, TakesTheSlotsInTurnInTheStationsFrame) {
  const std::vector<Eigen::Vector2d> slots = {{0.06, 0.0}, {-0.04, 0.07}, {-0.04, -0.07}};
  const Eigen::Vector2d bin(2.65, 1.3);
  const auto near = [](const Eigen::Vector2d& got, double x, double y) {
    EXPECT_NEAR(got.x(), x, 1e-12);
    EXPECT_NEAR(got.y(), y, 1e-12);
  };
  near(placeSlot(slots, 0, bin, 0.0), 2.71, 1.3);
  near(placeSlot(slots, 1, bin, 0.0), 2.61, 1.37);
  near(placeSlot(slots, 2, bin, 0.0), 2.61, 1.23);
  near(placeSlot(slots, 3, bin, 0.0), 2.71, 1.3);  // a fourth can: the first slot again
  // A bin turned a quarter (yaw pi/2): its x axis is the map's +y, (0.06, 0) -> (0, 0.06) and
  // (-0.04, 0.07) -> (-0.07, -0.04).
  near(placeSlot(slots, 0, bin, M_PI / 2.0), 2.65, 1.36);
  near(placeSlot(slots, 1, bin, M_PI / 2.0), 2.58, 1.26);
  near(placeSlot({}, 5, bin, 1.0), 2.65, 1.3);
}

TEST(LastInside, IsWhereTheRayLeavesTheRectangle) {
  const Eigen::Vector2d half(0.155, 0.155);  // a bin 0.31 m across
  // From 0.06 m off the centre, straight back along -x: the wall at -0.155 is 0.215 away.
  EXPECT_NEAR(lastInside({0.06, 0.0}, {-1.0, 0.0}, half), 0.215, 1e-12);
  // From outside, away from it: never inside. Towards it: in at 0.145, out at 0.455.
  EXPECT_DOUBLE_EQ(lastInside({0.3, 0.0}, {1.0, 0.0}, half), 0.0);
  EXPECT_NEAR(lastInside({0.3, 0.0}, {-1.0, 0.0}, half), 0.455, 1e-12);
  // Parallel to a side it lies outside of: never inside.
  EXPECT_DOUBLE_EQ(lastInside({0.0, 0.2}, {-1.0, 0.0}, half), 0.0);
  // From the centre to a corner: 0.155 sqrt 2 = 0.21920.
  EXPECT_NEAR(lastInside({0.0, 0.0}, {-M_SQRT1_2, -M_SQRT1_2}, half), 0.21920, 1e-5);
}

TEST(PlaceDistance, KeepsTheChassisOutOfTheBin) {
  // The stock JetRover (front edge 0.16 ahead, 0.26 across), 2 cm clearance, the arm's 0.34.
  const BaseOutline stock{0.16, 0.26};
  SkillRequest bin;
  bin.station_position = Eigen::Vector3d(2.65, 1.3, 0.0);
  bin.station_size = Eigen::Vector2d(0.31, 0.31);
  // From the west (facing +x) to the far slot (2.71, 1.3): the near wall is 0.215 behind it,
  // so 0.215 + 0.16 + 0.02 = 0.395. At 0.34 the front would stand at 2.53, past the wall at
  // 2.495: the hand-placed world's every failed delivery.
  EXPECT_NEAR(placeDistance(bin, {2.71, 1.3}, 0.0, stock, 0.02, 0.34), 0.395, 1e-12);
  // The near slot (2.61, 1.37): the centre and the right corner are 0.115 inside, the left
  // corner (y 1.50) misses the bin; 0.115 + 0.18 = 0.295 < 0.34, so the arm's 0.34.
  EXPECT_DOUBLE_EQ(placeDistance(bin, {2.61, 1.37}, 0.0, stock, 0.02, 0.34), 0.34);
  // The far slot from the north (facing -y): the corners at x 2.58 and 2.84; 2.58 is inside,
  // 0.155 from the wall at y 1.455, so 0.155 + 0.18 = 0.335 < 0.34.
  EXPECT_DOUBLE_EQ(placeDistance(bin, {2.71, 1.3}, -M_PI / 2.0, stock, 0.02, 0.34), 0.34);
  // The bin turned a quarter, approached along its own x axis (facing +y): its slot (0.06, 0)
  // is at (2.65, 1.36), and the same 0.395 as the first case.
  bin.station_yaw = M_PI / 2.0;
  EXPECT_NEAR(placeDistance(bin, {2.65, 1.36}, M_PI / 2.0, stock, 0.02, 0.34), 0.395, 1e-12);
  // A point station has no footprint to keep out of: the arm's distance.
  bin.station_size = Eigen::Vector2d::Zero();
  EXPECT_DOUBLE_EQ(placeDistance(bin, {2.65, 1.36}, M_PI / 2.0, stock, 0.02, 0.34), 0.34);
}

TEST(InBaseFrame, RotatesTheOffsetByMinusTheYaw) {
  // Robot at (1, 2) facing +y (yaw pi/2): a point 0.38 m further along +y is 0.38 ahead, and
  // one at (0.9, 2.4), 0.1 m towards -x, is 0.1 m to the robot's left.
  Eigen::Vector2d p = inBaseFrame({1.0, 2.38}, {1.0, 2.0}, M_PI / 2.0);
  EXPECT_NEAR(p.x(), 0.38, 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  p = inBaseFrame({0.9, 2.4}, {1.0, 2.0}, M_PI / 2.0);
  EXPECT_NEAR(p.x(), 0.4, 1e-12);
  EXPECT_NEAR(p.y(), 0.1, 1e-12);
  // Yaw 0.05 (the twin's goal tolerance) turns a point 0.38 ahead by 0.38 sin 0.05 = 0.0190.
  p = inBaseFrame({0.38, 0.0}, {0.0, 0.0}, 0.05);
  EXPECT_NEAR(p.y(), -0.0190, 1e-4);
}

TEST(ApproachCommand, CentresTheTargetAtTheGraspDistanceWithYawHeld) {
  // target 0.55 ahead and 0.1 left: error (0.2, 0.1), gain 1 -> (0.2, 0.1), under the limit
  ApproachCommand c = approachCommand(Eigen::Vector2d(0.55, 0.1), 0.35, 1.0, 0.3, 0.02);
  EXPECT_NEAR(c.vx, 0.2, 1e-12);
  EXPECT_NEAR(c.vy, 0.1, 1e-12);
  EXPECT_FALSE(c.done);
  c = approachCommand(Eigen::Vector2d(1.35, 0.0), 0.35, 1.0, 0.3, 0.02);  // clipped to 0.3
  EXPECT_NEAR(c.vx, 0.3, 1e-12);
  EXPECT_TRUE(approachCommand(Eigen::Vector2d(0.36, -0.01), 0.35, 1.0, 0.3, 0.02).done);
  EXPECT_EQ(c.wz, 0.0);
}

TEST(ApproachCommand, ADifferentialBaseTurnsToFaceTheTargetAndDrivesOnlyOnceItNearlyDoes) {
  // target 0.55 ahead and 0.1 left: bearing atan2(0.1, 0.55) = 0.17985 rad, under 0.3, so it
  // turns at gain 1 x 0.17985 and drives at 1 x (0.55 - 0.35) = 0.2, never sideways
  ApproachCommand c =
      differentialApproachCommand(Eigen::Vector2d(0.55, 0.1), 0.35, 1.0, 0.3, 1.0, 0.02);
  EXPECT_NEAR(c.wz, 0.17985, 1e-5);
  EXPECT_NEAR(c.vx, 0.2, 1e-12);
  EXPECT_EQ(c.vy, 0.0);
  EXPECT_FALSE(c.done);
  // (0.2, 0.3): bearing 0.98279; gain 2 asks 1.9656 rad/s, clipped to 1.5; beyond 0.3 rad it
  // turns in place
  c = differentialApproachCommand(Eigen::Vector2d(0.2, 0.3), 0.35, 2.0, 0.3, 1.5, 0.02);
  EXPECT_NEAR(c.wz, 1.5, 1e-12);
  EXPECT_EQ(c.vx, 0.0);
  // behind the base (bearing pi): it turns around first
  c = differentialApproachCommand(Eigen::Vector2d(-0.3, 0.0), 0.35, 1.0, 0.3, 1.0, 0.02);
  EXPECT_NEAR(c.wz, 1.0, 1e-12);
  EXPECT_EQ(c.vx, 0.0);
  // within 0.02 on x and y: done, and the command is zero
  c = differentialApproachCommand(Eigen::Vector2d(0.36, -0.01), 0.35, 1.0, 0.3, 1.0, 0.02);
  EXPECT_TRUE(c.done);
  EXPECT_EQ(c.wz, 0.0);
}

TEST(ApproachCommand, TheBaseIsNamedOmnidirectionalOrDifferential) {
  EXPECT_EQ(baseKinematicsFrom("omnidirectional"), BaseKinematics::kOmnidirectional);
  EXPECT_EQ(baseKinematicsFrom("differential"), BaseKinematics::kDifferential);
  EXPECT_THROW(baseKinematicsFrom("mecanum"), std::invalid_argument);
}

OccupancyGrid grid() {
  OccupancyGrid g;
  g.resolution = 0.1;
  g.width = g.height = 40;  // 4 m x 4 m from (0, 0)
  g.data.assign(1600, 0);
  g.data[static_cast<std::size_t>(20 * 40 + 25)] = 100;  // occupied cell around (2.55, 2.05)
  return g;
}

TEST(DiscCollides, SeesObstaclesUnknownCellsAndTheMapEdge) {
  OccupancyGrid g = grid();
  EXPECT_TRUE(discCollides(g, 2.55, 2.05, 0.1));
  EXPECT_FALSE(discCollides(g, 1.0, 1.0, 0.2));
  EXPECT_TRUE(discCollides(g, 0.05, 1.0, 0.2));  // leaves the map
  g.data[static_cast<std::size_t>(10 * 40 + 10)] = -1;
  EXPECT_TRUE(discCollides(g, 1.05, 1.05, 0.1));  // unknown
}

TEST(FreeStandoff, RotatesAroundTheTargetWhenTheDirectPoseIsBlocked) {
  const OccupancyGrid g = grid();
  // Target (3.05, 2.05); robot straight to its -x side: direct standoff (2.55, 2.05) is blocked.
  const auto p =
      freeStandoff(g, Eigen::Vector3d(1.0, 2.05, 0), Eigen::Vector3d(3.05, 2.05, 0), 0.5, 0.15);
  ASSERT_TRUE(p);
  EXPECT_NEAR(std::hypot(p->x - 3.05, p->y - 2.05), 0.5, 1e-9);
  EXPECT_FALSE(discCollides(g, p->x, p->y, 0.15));
  EXPECT_GT(std::hypot(p->x - 2.55, p->y - 2.05), 0.2);  // not the blocked direct pose
}

TEST(FreeStandoff, KeepsTheFootprintClearOfTheContainersMemoryKnowsOnTheFloor) {
  OccupancyGrid g = grid();
  g.data.assign(g.data.size(), 0);  // nothing on the map
  // Target (2, 2), robot at (0.5, 2): the direct standoff at 0.5 is (1.5, 2). A can at
  // (1.5, 2.15) is 0.15 from it, under 0.15 + 0.05: rotated +30 degrees about the target,
  // (2 + 0.5 cos 210°, 2 + 0.5 sin 210°) = (1.5670, 1.75), 0.4056 from the can, facing the
  // target at atan2(0.25, 0.4330) = 30°.
  const std::vector<Eigen::Vector2d> can = {{1.5, 2.15}};
  const Eigen::Vector3d robot(0.5, 2.0, 0), target(2.0, 2.0, 0);
  auto p = freeStandoff(g, robot, target, 0.5, 0.15, can, 0.05);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 1.5670, 1e-4);
  EXPECT_NEAR(p->y, 1.75, 1e-9);
  EXPECT_NEAR(p->yaw, M_PI / 6.0, 1e-9);
  // Without the can, or with it 0.25 away, the direct pose.
  p = freeStandoff(g, robot, target, 0.5, 0.15, {{1.5, 2.25}}, 0.05);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 1.5, 1e-9);
  EXPECT_NEAR(p->y, 2.0, 1e-9);
  // A ring of cans 0.5 around the target at every 30 degrees blocks every pose: the map
  // alone decides, and the direct pose is free on it.
  std::vector<Eigen::Vector2d> ring;
  for (int k = 0; k < 12; ++k) {
    ring.emplace_back(2.0 + 0.5 * std::cos(k * M_PI / 6.0), 2.0 + 0.5 * std::sin(k * M_PI / 6.0));
  }
  p = freeStandoff(g, robot, target, 0.5, 0.15, ring, 0.05);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 1.5, 1e-9);
  EXPECT_FALSE(clearOf(ring, 1.5, 2.0, 0.2));
  EXPECT_TRUE(clearOf({}, 1.5, 2.0, 0.2));
}

class Recorder : public SkillBackend {
 public:
  SkillResult navigate(const SkillRequest&, const Preempted&) override { return hit("navigate"); }
  SkillResult approach(const SkillRequest&, const Preempted&) override { return hit("approach"); }
  SkillResult grasp(const SkillRequest&, const Preempted&) override { return hit("grasp"); }
  SkillResult deliver(const SkillRequest&, const Preempted&) override { return hit("deliver"); }
  SkillResult verify(const SkillRequest&, const Preempted&) override { return hit("verify"); }
  SkillResult extendArm(const SkillRequest&, const Preempted&) override { return hit("extend"); }
  SkillResult retractArm(const SkillRequest&, const Preempted&) override { return hit("retract"); }
  std::string last;

 private:
  SkillResult hit(const std::string& name) {
    last = name;
    return succeeded("ok");
  }
};

TEST(TargetOfClass, TakesTheNearestOfTheRequestedClassOnly) {
  // A blue can 0.4 m ahead, red cans 0.6 m and (0.5, 0.5) = 0.707 m away.
  const std::vector<BaseDetection> seen = {
      {"blue_can", {0.4, 0.0}}, {"red_can", {0.5, 0.5}}, {"red_can", {0.6, 0.0}}};
  EXPECT_EQ(*targetOfClass(seen, "red_can"), Eigen::Vector2d(0.6, 0.0));
  EXPECT_EQ(*targetOfClass(seen, ""), Eigen::Vector2d(0.4, 0.0));
  EXPECT_FALSE(targetOfClass(seen, "green_can"));
}

TEST(OutsideStations, DropsWhatTheBaseSeesInsideAStationsFootprint) {
  // The twin's bin_red: a 0.31 m square about (2.65, 1.3), yaw 0, and a point station at
  // (0, -2) judged by a 0.15 m radius.
  const memory::StaticMemory bins(
      {"red_can"}, {{"bin_red", Eigen::Vector3d(2.65, 1.3, 0), 0.0, {"red_can"}, {0.31, 0.31}},
                    {"spot", Eigen::Vector3d(0, -2, 0), 0.0, {"red_can"}}});
  const std::vector<BaseDetection> seen = {
      {"red_can", {0.45, 0.0}},   // the base at (2.2, 1.3) facing +x: (2.65, 1.30), the centre
      {"red_can", {0.56, 0.14}},  // (2.76, 1.44): 0.11 and 0.14 off the centre, inside
      {"red_can", {0.45, 0.2}},   // (2.65, 1.50): 0.20 off the centre across, outside
      {"red_can", {0.3, 0.0}}};   // (2.50, 1.30): 0.15 before the centre, inside by 5 mm
  const auto kept = outsideStations(seen, {2.2, 1.3}, 0.0, bins, 0.15);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].position, Eigen::Vector2d(0.45, 0.2));
  // Facing +y from (2.65, 0.85), 0.45 ahead is the bin's centre again; 0.25 ahead is
  // (2.65, 1.10), 0.2 before it, outside.
  const auto turned = outsideStations({{"red_can", {0.45, 0.0}}, {"red_can", {0.25, 0.0}}},
                                      {2.65, 0.85}, M_PI / 2, bins, 0.15);
  ASSERT_EQ(turned.size(), 1u);
  EXPECT_EQ(turned[0].position, Eigen::Vector2d(0.25, 0.0));
  // The point station: (0.1, -1.9) is 0.141 from it, inside; (0.2, -2) is 0.2, outside.
  const auto at_spot = outsideStations({{"red_can", {0.1, 0.1}}, {"red_can", {0.2, 0.0}}},
                                       {0.0, -2.0}, 0.0, bins, 0.15);
  ASSERT_EQ(at_spot.size(), 1u);
  EXPECT_EQ(at_spot[0].position, Eigen::Vector2d(0.2, 0.0));
}

TEST(JointsReached, NeedsAFreshReadingOfEveryJointWithinTolerance) {
  const std::vector<std::string> names = {"joint1", "joint2"};
  const std::vector<double> goal = {0.0, -0.6};
  std::string why;
  // Commanded at t = 10: joint2 at -0.58 is within 0.05 of -0.6; both read at 10.5.
  JointReadings readings = {{"joint1", {0.01, 10.5}}, {"joint2", {-0.58, 10.5}}};
  EXPECT_TRUE(jointsReached(names, goal, readings, 10.0, 0.05, why)) << why;
  // Blocked: joint2 stays at -0.31.
  readings["joint2"] = {-0.31, 11.0};
  EXPECT_FALSE(jointsReached(names, goal, readings, 10.0, 0.05, why));
  EXPECT_EQ(why, "joint2 at -0.310, goal -0.600");
  // A reading from before the command proves nothing; a silent joint neither.
  readings["joint2"] = {-0.6, 9.9};
  EXPECT_FALSE(jointsReached(names, goal, readings, 10.0, 0.05, why));
  EXPECT_EQ(why, "joint2 reported no position since the command");
  readings.erase("joint2");
  EXPECT_FALSE(jointsReached(names, goal, readings, 10.0, 0.05, why));
}

TEST(FirstSilentJoint, NamesTheFirstJointThatNeverReported) {
  const std::vector<std::string> names = {"joint1", "joint2", "r_joint"};
  JointReadings readings = {{"joint1", {0.0, 1.0}}};
  EXPECT_EQ(firstSilentJoint(names, readings), std::optional<std::string>("joint2"));
  readings["joint2"] = {0.3, 1.0};
  EXPECT_EQ(firstSilentJoint(names, readings), std::optional<std::string>("r_joint"));
  readings["r_joint"] = {0.0, 0.0};  // an old reading still counts: the servo is there
  EXPECT_FALSE(firstSilentJoint(names, readings));
}

TEST(ExecuteSkill, DispatchesByNameAndReportsPreemption) {
  Recorder backend;
  SkillRequest request;
  request.skill = "grasp";
  request.primitive = Primitive::kGrasp;
  EXPECT_TRUE(executeSkill(request, backend, [] { return false; }).success);
  EXPECT_EQ(backend.last, "grasp");
  const SkillResult preempted = executeSkill(request, backend, [] { return true; });
  EXPECT_FALSE(preempted.success);
  EXPECT_EQ(preempted.failure, SkillFailure::kPreempted);
  EXPECT_EQ(preempted.reason, "preempted");
}

TEST(SkillResults, AFailureCarriesItsKindAndASuccessNone) {
  const SkillResult done = succeeded("arm at carry");
  EXPECT_TRUE(done.success && done.verified);
  EXPECT_EQ(done.failure, SkillFailure::kNone);
  EXPECT_FALSE(succeeded("sim_world models no arm", false).verified);
  const SkillResult missed = failed(SkillFailure::kGraspMissed, "gripper closed on nothing", true);
  EXPECT_FALSE(missed.success);
  EXPECT_TRUE(missed.verified);
  EXPECT_EQ(missed.failure, SkillFailure::kGraspMissed);
  EXPECT_EQ(failed(Failure{SkillFailure::kOutOfReach, "too far"}).failure,
            SkillFailure::kOutOfReach);
  // checked: the kind only when it failed; verified either way.
  EXPECT_EQ(checked(true, SkillFailure::kPlaceFailed, "in", "not in").failure, SkillFailure::kNone);
  EXPECT_EQ(checked(true, SkillFailure::kPlaceFailed, "in", "not in").reason, "in");
  const SkillResult out = checked(false, SkillFailure::kPlaceFailed, "in", "not in");
  EXPECT_EQ(out.failure, SkillFailure::kPlaceFailed);
  EXPECT_EQ(out.reason, "not in");
  EXPECT_TRUE(out.verified);
  // The names are SkillOutcome.msg's constants.
  EXPECT_STREQ(toString(SkillFailure::kTargetNotInView), "TARGET_NOT_IN_VIEW");
  EXPECT_STREQ(toString(SkillFailure::kLostInTransit), "LOST_IN_TRANSIT");
}

TEST(ExecuteSkill, RunsThePapersPilotPlanOnTheBackendPrimitives) {
  // The ten actions of the paper's example plan, each to the primitive it runs.
  const std::vector<std::pair<planner::Step, std::string>> plan = {
      {{"navigate_to_container", 4, "", std::nullopt}, "navigate"},
      {{"align_base", 4, "", std::nullopt}, "approach"},
      {{"extend_arm", 4, "", std::nullopt}, "extend"},
      {{"grasp", 4, "", std::nullopt}, "grasp"},
      {{"retract_arm", 0, "", std::nullopt}, "retract"},
      {{"navigate_to_bin", 0, "bin_red", std::nullopt}, "navigate"},
      {{"align_base", 0, "bin_red", std::nullopt}, "navigate"},
      {{"extend_arm", 0, "bin_red", std::nullopt}, "extend"},
      {{"place_inside_bin", 0, "bin_red", std::nullopt}, "deliver"},
      {{"retract_arm", 0, "", std::nullopt}, "retract"}};
  const std::vector<planner::MemoryRecord> records = {record()};
  Recorder backend;
  for (const auto& [step, primitive] : plan) {
    const Resolution resolution = resolveStep(step, records, statics(), routes());
    ASSERT_TRUE(resolution.request) << step.skill << ": " << resolution.error;
    EXPECT_TRUE(executeSkill(*resolution.request, backend, [] { return false; }).success);
    EXPECT_EQ(backend.last, primitive) << step.skill;
  }
  EXPECT_EQ(
      resolveStep({"place_inside_bin", 4, "", std::nullopt}, records, statics(), routes()).error,
      "place_inside_bin needs a station");
  EXPECT_EQ(resolveStep({"align_base", 0, "", std::nullopt}, records, statics(), routes()).error,
            "align_base needs an entity");
  EXPECT_FALSE(primitiveOf(routes(), "teleport", false));
}

TEST(SkillRoutes, ComeFromSkillsYamlAndRefuseWhatTheExecutorCannotRun) {
  // The shipped file: align_base is the approach at a container, the navigation at a bin.
  EXPECT_EQ(primitiveOf(routes(), "align_base", false), Primitive::kApproach);
  EXPECT_EQ(primitiveOf(routes(), "align_base", true), Primitive::kNavigate);
  EXPECT_EQ(primitiveOf(routes(), "place_inside_bin", true), Primitive::kDeliver);
  EXPECT_EQ(primitiveOf(routes(), "deliver", true), Primitive::kDeliver);  // no at_station: runs
  EXPECT_EQ(routes().size(), 11u);  // 5 default skills, 7 live pilot ones, grasp in both
  const auto refusal = [](const std::string& yaml) {
    try {
      skillRoutes(planner::parseSkillProfiles(yaml));
    } catch (const memory::MemoryError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal("p: {dance: {args: {}}}"),
            "skills: p.dance: no `runs`: the executor does not know what it does");
  EXPECT_EQ(refusal("p: {dance: {runs: twirl}}"),
            "skills: p.dance.runs: unknown primitive 'twirl' (navigate, approach, grasp, deliver, "
            "verify, extend_arm or retract_arm)");
  EXPECT_EQ(refusal("a: {go: {runs: navigate}}\nb: {go: {runs: approach}}"),
            "skills: b.go runs other primitives than a.go: a skill's name means one thing");
  EXPECT_EQ(refusal("a: {go: {runs: navigate}}\nb: {go: {runs: navigate}}"), "accepted");
}

TEST(DrivingPose, LooksWithAWristCameraOnlyWhileTheHandIsEmpty) {
  // A deck camera sees past the folded arm, with or without a can.
  EXPECT_EQ(drivingPose(false, false), "carry");
  EXPECT_EQ(drivingPose(false, true), "carry");
  // A wrist camera sees where the arm points: at the floor ahead, unless a can is carried.
  EXPECT_EQ(drivingPose(true, false), "look");
  EXPECT_EQ(drivingPose(true, true), "carry");
}

}  // namespace
}  // namespace adm::manipulation
