#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <tuple>

#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "adm/perception/detector.hpp"

namespace adm::perception {
namespace {

const CameraModel kCamera{500.0, 500.0, 320.0, 240.0, 640, 480};

/// A grey scene at 2.5 m with one upright can (a 0.066 x 0.12 m front face) whose axis is at
/// `axis` in the optical frame, drawn in `bgr`.
void drawCan(cv::Mat& image, cv::Mat& depth, const Eigen::Vector3d& axis, double diameter,
             const cv::Scalar& bgr) {
  const double front = axis.z() - diameter / 2;
  const double u = kCamera.fx * axis.x() / axis.z() + kCamera.cx;
  const double v = kCamera.fy * axis.y() / axis.z() + kCamera.cy;
  const int half_w = static_cast<int>(std::round(kCamera.fx * diameter / 2 / front));
  const int half_h = static_cast<int>(std::round(kCamera.fy * 0.06 / front));
  const cv::Rect box(static_cast<int>(std::round(u)) - half_w,
                     static_cast<int>(std::round(v)) - half_h, 2 * half_w, 2 * half_h);
  cv::rectangle(image, box, bgr, cv::FILLED);
  depth(box).setTo(static_cast<float>(front));
}

struct Scene {
  cv::Mat image{480, 640, CV_8UC3, cv::Scalar(110, 110, 110)};
  cv::Mat depth{480, 640, CV_32FC1, cv::Scalar(2.5F)};
};

DetectorConfig config() {
  return loadDetectorConfig(std::string(ADM_CONFIG_DIR) + "/perception_classes.yaml");
}

TEST(Config, TheSegmentationValuesComeFromTheSharedFile) {
  // config/perception_classes.yaml, which tello_bridge reads too (test_drone_detection.py).
  const DetectorConfig shipped = config();
  EXPECT_DOUBLE_EQ(shipped.relative_value_floor, 0.3);
  EXPECT_EQ(shipped.min_value, 12);
  EXPECT_DOUBLE_EQ(shipped.white_patch_share, 0.05);
  EXPECT_DOUBLE_EQ(shipped.max_white_gain, 3.0);
  EXPECT_DOUBLE_EQ(shipped.min_area, 30.0);  // min_area_onboard; the drone's is 12
  EXPECT_DOUBLE_EQ(shipped.size_tolerance, 0.5);
  const std::string path = ::testing::TempDir() + "adm_classes.yaml";
  {
    std::ofstream out(path);
    out << "relative_value_floor: 0.4\nmin_value: 20\nwhite_patch_share: 0.1\n"
           "max_white_gain: 2.0\nmin_area_onboard: 50\n"
           "classes:\n  - {name: red_can, hsv: [[0, 120, 70], [8, 255, 255]], diameter: 0.066}\n";
  }
  const DetectorConfig changed = loadDetectorConfig(path);
  EXPECT_DOUBLE_EQ(changed.relative_value_floor, 0.4);
  EXPECT_EQ(changed.min_value, 20);
  EXPECT_DOUBLE_EQ(changed.white_patch_share, 0.1);
  EXPECT_DOUBLE_EQ(changed.max_white_gain, 2.0);
  EXPECT_DOUBLE_EQ(changed.min_area, 50.0);
}

TEST(Config, TheAbsenceRuleComesFromTheSharedFile) {
  // The synthetic sensors read the same two values (test_absence.py); the file's are the
  // core's defaults, which the benchmark's camera does not use (its unit is a cell).
  const DetectorConfig shipped = config();
  EXPECT_DOUBLE_EQ(shipped.absence.match_radius, 0.15);
  EXPECT_DOUBLE_EQ(shipped.absence.confidence, 0.9);
  EXPECT_DOUBLE_EQ(shipped.absence.match_radius, memory::AbsenceRule{}.match_radius);
  EXPECT_DOUBLE_EQ(shipped.absence.confidence, memory::AbsenceRule{}.confidence);
  const std::string path = ::testing::TempDir() + "adm_absence.yaml";
  {
    std::ofstream out(path);
    out << "absence_match_radius: 0.25\nabsence_confidence: 0.8\n"
           "classes:\n  - {name: red_can, hsv: [[0, 120, 70], [8, 255, 255]], diameter: 0.066}\n";
  }
  const DetectorConfig changed = loadDetectorConfig(path);
  EXPECT_DOUBLE_EQ(changed.absence.match_radius, 0.25);
  EXPECT_DOUBLE_EQ(changed.absence.confidence, 0.8);
}

TEST(Segment, SharedVectors) {
  // test/fixtures/segmentation: the PNGs and the blobs worked out by hand in vectors.yaml,
  // which tello_bridge's detect_blobs matches too (test_drone_detection.py).
  const std::string dir = std::string(ADM_SOURCE_DIR) + "/test/fixtures/segmentation/";
  const YAML::Node vectors = YAML::LoadFile(dir + "vectors.yaml");
  ASSERT_GE(vectors["cases"].size(), 5U);
  for (const auto& c : vectors["cases"]) {
    const std::string image = c["image"].as<std::string>();
    const cv::Mat bgr = cv::imread(dir + image);
    ASSERT_FALSE(bgr.empty()) << image;
    DetectorConfig cfg = config();
    cfg.min_area = c["min_area"].as<double>();
    using Found = std::tuple<std::string, double, double, double>;
    std::multiset<Found> found, expected;
    for (const ColourBlob& b : segment(bgr, cfg)) {
      found.emplace(b.cls->name, b.area, b.centroid.x, b.centroid.y);
    }
    for (const auto& b : c["blobs"]) {
      expected.emplace(b["class"].as<std::string>(), b["area"].as<double>(), b["u"].as<double>(),
                       b["v"].as<double>());
    }
    EXPECT_EQ(found, expected) << image << " at min_area " << cfg.min_area;
  }
}

TEST(Geometry, BackProjectionAndFrustumByHand) {
  // u = 420 is 100 px right of the centre: at 2 m that is 100 * 2 / 500 = 0.4 m.
  const Eigen::Vector3d p = backProject(420, 240, 2.0, kCamera);
  EXPECT_DOUBLE_EQ(p.x(), 0.4);
  EXPECT_DOUBLE_EQ(p.y(), 0.0);
  EXPECT_TRUE(inFrustum(p, kCamera, 0.15, 3.0));
  EXPECT_FALSE(inFrustum(Eigen::Vector3d(2.0, 0, 1.0), kCamera, 0.15, 3.0));  // u = 1320
  EXPECT_FALSE(inFrustum(Eigen::Vector3d(0, 0, 4.0), kCamera, 0.15, 3.0));    // too far
  EXPECT_FALSE(inFrustum(Eigen::Vector3d(0, 0, -1.0), kCamera, 0.15, 3.0));   // behind
}

TEST(Absence, OnlyFloorHeightDetectionsCount) {
  EXPECT_TRUE(onFloor({0.4, 0.0, 0.06}, 0.15));   // a standing can's centroid
  EXPECT_TRUE(onFloor({0.4, 0.0, 0.033}, 0.15));  // lying
  EXPECT_FALSE(onFloor({0.3, 0.0, 0.22}, 0.15));  // in the gripper at carry
}

TEST(Confidence, GrowsWithFillAndValidDepth) {
  EXPECT_NEAR(detectionConfidence(1.0, 1.0), 0.98, 1e-12);
  EXPECT_NEAR(detectionConfidence(0.5, 0.5), 0.64, 1e-12);
  EXPECT_LT(detectionConfidence(0.2, 0.3), detectionConfidence(0.9, 0.9));
}

TEST(Detect, LocalizesACanOnItsAxisWithin3cmAt1m) {
  Scene s;
  drawCan(s.image, s.depth, Eigen::Vector3d(0.1, 0.05, 1.0), 0.066, cv::Scalar(30, 30, 220));
  drawCan(s.image, s.depth, Eigen::Vector3d(-0.2, 0.0, 1.4), 0.066, cv::Scalar(220, 80, 30));
  std::vector<std::string> rejections;
  const auto found = detect(s.image, s.depth, kCamera, config(), &rejections);
  ASSERT_EQ(found.size(), 2u);
  for (const auto& d : found) {
    const Eigen::Vector3d truth = d.class_name == "red_can" ? Eigen::Vector3d(0.1, 0.05, 1.0)
                                                            : Eigen::Vector3d(-0.2, 0.0, 1.4);
    EXPECT_LT((d.position - truth).norm(), 0.03) << d.class_name << " " << d.position.transpose();
    EXPECT_NEAR(d.diameter, 0.066, 0.01);
    EXPECT_GE(d.confidence, 0.55);
  }
  EXPECT_TRUE(rejections.empty());
}

TEST(Detect, SampleStrideKeepsABlobNearMaxPoints) {
  EXPECT_EQ(sampleStride(1500, 1500), 1);   // small enough: every pixel
  EXPECT_EQ(sampleStride(1501, 1500), 2);   // 1501 / 4 = 375
  EXPECT_EQ(sampleStride(6000, 1500), 2);   // 6000 / 4 = 1500, just in
  EXPECT_EQ(sampleStride(20000, 1500), 4);  // 20000 / 9 = 2222 > 1500; / 16 = 1250
  EXPECT_EQ(sampleStride(20000, 0), 1);     // 0: no limit
}

TEST(Detect, ACloseCanSampledStillLocalizesOnItsAxis) {
  // 0.3 m away the can covers ~ 0.066 / 0.3 * fx pixels across: thousands of pixels, sampled.
  Scene s;
  drawCan(s.image, s.depth, Eigen::Vector3d(0.0, 0.0, 0.3), 0.066, cv::Scalar(30, 30, 220));
  DetectorConfig sampled = config();
  sampled.max_blob_points = 200;
  std::vector<std::string> rejections;
  const auto found = detect(s.image, s.depth, kCamera, sampled, &rejections);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_LT((found[0].position - Eigen::Vector3d(0.0, 0.0, 0.3)).norm(), 0.01);
  EXPECT_GT(found[0].pixels, 200u * 4u);  // the blob's own size, not the sample's
}

TEST(Detect, RejectsTheRightColourAtTheWrongSizeAndBlobsWithoutDepth) {
  Scene s;
  drawCan(s.image, s.depth, Eigen::Vector3d(0.0, 0.0, 1.0), 0.30, cv::Scalar(30, 30, 220));
  drawCan(s.image, s.depth, Eigen::Vector3d(0.4, 0.0, 1.0), 0.066, cv::Scalar(220, 80, 30));
  cv::Mat no_depth = s.depth.clone();
  std::vector<std::string> rejections;
  EXPECT_TRUE(detect(s.image, s.depth, kCamera, config(), &rejections).size() == 1u);
  EXPECT_EQ(rejections, std::vector<std::string>{"wrong_size"});
  no_depth.setTo(0.0F);
  rejections.clear();
  EXPECT_TRUE(detect(s.image, no_depth, kCamera, config(), &rejections).empty());
  EXPECT_EQ(rejections, (std::vector<std::string>{"no_valid_depth", "no_valid_depth"}));
}

TEST(Light, ValueFloorDropsInADimSceneButNotBelowTheMinimum) {
  EXPECT_EQ(adaptiveValueFloor(70, 255.0, 0.3, 12), 70);  // 0.3 * 255 = 76.5: the configured 70
  EXPECT_EQ(adaptiveValueFloor(70, 53.0, 0.3, 12), 16);   // 0.3 * 53 = 15.9
  EXPECT_EQ(adaptiveValueFloor(70, 20.0, 0.3, 12), 12);   // 6: the minimum
}

TEST(Light, BrightLevelIsThe90thPercentileOfV) {
  cv::Mat hsv(10, 10, CV_8UC3, cv::Scalar(0, 0, 50));
  hsv(cv::Rect(0, 0, 10, 1)).setTo(cv::Scalar(0, 0, 200));  // 10 % of the pixels at 200
  EXPECT_EQ(brightLevel(hsv), 50.0);                        // the 90th pixel of 100 is 50
  hsv(cv::Rect(0, 1, 10, 1)).setTo(cv::Scalar(0, 0, 200));  // 20 %
  EXPECT_EQ(brightLevel(hsv), 200.0);
}

TEST(Light, WhitePatchGainsNeutraliseTheBrightestNeutralPixels) {
  // A warm room: a dim floor (50, 75, 100) and 10 % of brighter white (100, 150, 200), both
  // saturation 0.5, and 10 % of a red can (30, 30, 220), saturation 0.86. The less saturated
  // half is floor and white; its brightest 5 % are white, so the illuminant is
  // (100, 150, 200): blue is raised 2x and green 4/3, whatever the red can's brightness.
  cv::Mat bgr(20, 20, CV_8UC3, cv::Scalar(50, 75, 100));
  bgr(cv::Rect(0, 0, 20, 2)).setTo(cv::Scalar(100, 150, 200));
  bgr(cv::Rect(0, 2, 20, 2)).setTo(cv::Scalar(30, 30, 220));
  const cv::Vec3d gains = whitePatchGains(bgr, 0.05, 3.0);
  EXPECT_NEAR(gains[0], 2.0, 1e-12);
  EXPECT_NEAR(gains[1], 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(gains[2], 1.0, 1e-12);
  EXPECT_NEAR(whitePatchGains(bgr, 0.05, 1.5)[0], 1.5, 1e-12);  // capped
  // Grey walls with a red and a blue can brighter than them: the cans are not the white.
  cv::Mat cans(20, 20, CV_8UC3, cv::Scalar(110, 110, 110));
  cans(cv::Rect(0, 0, 20, 3)).setTo(cv::Scalar(30, 30, 220));
  cans(cv::Rect(0, 3, 20, 1)).setTo(cv::Scalar(220, 80, 30));
  EXPECT_EQ(whitePatchGains(cans, 0.05, 3.0), cv::Vec3d(1, 1, 1));
}

TEST(Light, PercentileOfCountsOnlyTheMaskedPixels) {
  cv::Mat values(1, 10, CV_8UC1);
  for (int i = 0; i < 10; ++i) values.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(10 * i);
  EXPECT_EQ(percentileOf(values, 0.5, cv::Mat()), 40.0);  // the 5th of 0, 10, .., 90
  cv::Mat upper = values >= 50;                           // 50 .. 90
  EXPECT_EQ(percentileOf(values, 0.5, upper), 70.0);      // 2.5 of 5: the 3rd
}

TEST(Size, BlobCutsByAnOccluderOrTheBorderOnly) {
  cv::Mat depth(100, 100, CV_32FC1, cv::Scalar(2.0F));  // floor behind, 2 m
  cv::Mat blob = cv::Mat::zeros(100, 100, CV_8UC1);
  const cv::Rect box(40, 30, 10, 30);
  blob(box).setTo(255);
  depth(box).setTo(1.0F);
  BlobCuts cuts = blobCuts(blob, box, depth, 0.03);
  EXPECT_FALSE(cuts.left || cuts.right || cuts.top || cuts.bottom);  // farther all round
  depth(cv::Rect(30, 0, 10, 100)).setTo(0.8F);  // a box 0.2 m nearer, just left of the blob
  cuts = blobCuts(blob, box, depth, 0.03);
  EXPECT_TRUE(cuts.left);
  EXPECT_FALSE(cuts.right || cuts.top || cuts.bottom);
  EXPECT_TRUE(cuts.horizontal());
  depth(cv::Rect(30, 0, 10, 100)).setTo(0.98F);  // 2 cm nearer: within the margin, a neighbour
  EXPECT_FALSE(blobCuts(blob, box, depth, 0.03).left);
  const cv::Rect at_top(60, 0, 10, 20);  // touching the image's top edge
  blob(at_top).setTo(255);
  depth(at_top).setTo(1.0F);
  cuts = blobCuts(blob, at_top, depth, 0.03);
  EXPECT_TRUE(cuts.top && cuts.vertical());
  EXPECT_FALSE(cuts.bottom || cuts.horizontal());
}

TEST(Size, FitsStandingLyingAndCutCansByHand) {
  ColourClass can;       // 0.066 x 0.12: with tolerance 0.5 the diameter may read 0.033 .. 0.099
  can.diameter = 0.066;  // and no side may exceed (0.12 + 0.066) * 1.5 = 0.279
  can.height = 0.12;
  const BlobCuts whole, left{true, false, false, false}, top{false, false, true, false};
  const BlobCuts left_top{true, false, true, false};
  EXPECT_TRUE(sizeFits(0.066, 0.13, whole, can, 0.5));      // standing
  EXPECT_TRUE(sizeFits(0.12, 0.07, whole, can, 0.5));       // lying across the view
  EXPECT_FALSE(sizeFits(0.30, 0.12, whole, can, 0.5));      // a red box
  EXPECT_FALSE(sizeFits(0.022, 0.13, whole, can, 0.5));     // a thin red strip
  EXPECT_TRUE(sizeFits(0.022, 0.13, left, can, 0.5));       // a third of a can behind an edge
  EXPECT_FALSE(sizeFits(0.022, 0.02, left, can, 0.5));      // too short for a can's side
  EXPECT_TRUE(sizeFits(0.066, 0.02, top, can, 0.5));        // the bottom of a can at the top edge
  EXPECT_FALSE(sizeFits(0.066, 0.13, left_top, can, 0.5));  // cut both ways: unjudgeable
}

TEST(Geometry, AxisLiesAQuarterPiOfTheRadiusBehindTheSurface) {
  // pi / 4 * 0.033 = 0.025918 m further along the ray.
  const Eigen::Vector3d axis = axisBehindSurface({0.0, 0.0, 1.0}, 0.033);
  EXPECT_NEAR(axis.z(), 1.025918, 1e-6);
  const Eigen::Vector3d slanted = axisBehindSurface({0.6, 0.0, 0.8}, 0.033);  // a 3-4-5 ray
  EXPECT_NEAR(slanted.x(), 0.6 + 0.6 * 0.025918, 1e-6);
  EXPECT_NEAR(slanted.z(), 0.8 + 0.8 * 0.025918, 1e-6);
}

TEST(Merge, PartsOfOneCanBecomeOneDetection) {
  const std::vector<ColourClass> classes = config().classes;  // diameters 0.066
  std::vector<Detection> parts = {
      {"red_can", {0.0, 0.0, 1.0}, 0.03, 0.6, 100},
      {"red_can", {0.04, 0.0, 1.0}, 0.03, 0.7, 300},   // 4 cm away: the same can
      {"blue_can", {0.04, 0.0, 1.0}, 0.066, 0.9, 50},  // another class there: another can
      {"red_can", {0.2, 0.0, 1.0}, 0.066, 0.8, 80}};   // 20 cm away: another red can
  const auto merged = mergeParts(parts, classes);
  ASSERT_EQ(merged.size(), 3U);
  EXPECT_NEAR(merged[0].position.x(), (0.0 * 100 + 0.04 * 300) / 400, 1e-12);  // 0.03
  EXPECT_EQ(merged[0].pixels, 400U);
  EXPECT_DOUBLE_EQ(merged[0].confidence, 0.7);
  EXPECT_EQ(merged[1].class_name, "blue_can");
  EXPECT_DOUBLE_EQ(merged[2].position.x(), 0.2);
}

TEST(Axis, AlongTheLongestExtentOrTheRoundEndsNormal) {
  // A can seen from the side: variances 0.0012 along y (0.12 m long: 0.12^2 / 12), 0.0003 across,
  // 0.00002 in depth. 0.0012 >= 1.5 * 0.0003: the axis is y.
  const Eigen::Vector3d side = canAxis(Eigen::Vector3d(0.0003, 0.0012, 0.00002).asDiagonal(), 1.5);
  EXPECT_NEAR(std::abs(side.y()), 1.0, 1e-9);
  // Its round end facing the camera: 0.00027 in x and y (r^2 / 4 of a 0.033 m disc), nearly
  // nothing in depth (z): not elongated, so the axis is the disc's normal, z.
  const Eigen::Vector3d end =
      canAxis(Eigen::Vector3d(0.00027, 0.00027, 0.000001).asDiagonal(), 1.5);
  EXPECT_NEAR(std::abs(end.z()), 1.0, 1e-9);
}

TEST(Axis, LyingOnlyWithAHorizontalAxisAndALowAxisPoint) {
  const ColourClass can;  // 0.066 across, 0.12 tall: halfway between 0.033 and 0.06 is 0.0465
  // Horizontal at yaw 0.5, the axis point 0.033 up: lying, at yaw 0.5 (and an axis has no head).
  const Eigen::Vector3d across(std::cos(0.5), std::sin(0.5), 0.0);
  ASSERT_TRUE(lyingAxisYaw(across, 0.033, can));
  EXPECT_NEAR(*lyingAxisYaw(across, 0.033, can), 0.5, 1e-9);
  // 40 degrees up from horizontal still lies; 50 does not.
  EXPECT_TRUE(lyingAxisYaw({std::cos(0.70), 0.0, std::sin(0.70)}, 0.033, can));
  EXPECT_FALSE(lyingAxisYaw({std::cos(0.87), 0.0, std::sin(0.87)}, 0.033, can));
  // A flat patch of a standing can cut at the top: horizontal axis, but the point is 0.06 up.
  EXPECT_FALSE(lyingAxisYaw(across, 0.06, can));
  EXPECT_FALSE(lyingAxisYaw(Eigen::Vector3d::Zero(), 0.033, can));  // unknown
}

TEST(Axis, ContainerOrientationPutsZOnTheAxis) {
  EXPECT_TRUE(containerOrientation(std::nullopt).isApprox(Eigen::Quaterniond::Identity()));
  // Lying at yaw 1.0: z goes to (cos 1, sin 1, 0).
  const Eigen::Vector3d z = containerOrientation(1.0) * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(z.isApprox(Eigen::Vector3d(std::cos(1.0), std::sin(1.0), 0.0), 1e-12));
}

}  // namespace
}  // namespace adm::perception
