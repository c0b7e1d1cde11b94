#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "adm/memory/absence.hpp"

namespace adm::perception {

/// A container colour class (config/perception_classes.yaml).
struct ColourClass {
  std::string name;
  std::vector<std::pair<cv::Scalar, cv::Scalar>> hsv_ranges;  ///< OpenCV HSV, inclusive
  double diameter = 0.066;                                    ///< metres
  double height = 0.12;                                       ///< metres, standing
};

struct DetectorConfig {
  std::vector<ColourClass> classes;
  double size_tolerance = 0.5;  ///< relative diameter error accepted
  double min_area = 30.0;       ///< pixels (the file's min_area_onboard)
  double min_depth = 0.15;      ///< metres: the D435i's minimum range
  double max_depth = 3.0;
  int outlier_neighbours = 20;  ///< PCL statistical outlier removal
  double outlier_stddev = 1.0;
  /// A blob's depth points are sampled on a grid down to about this many before the outlier
  /// filter: a can filling a close-up frame has 20,000, and the filter's k-d tree search on
  /// them cost 0.1 s a frame, while its centroid and covariance need far fewer.
  std::size_t max_blob_points = 1500;
  memory::AbsenceRule absence;     ///< the file's absence_match_radius, absence_confidence
  double absence_range = 2.0;      ///< candidates farther away are not judged absent
  double max_floor_height = 0.15;  ///< metres: a can's axis point higher is not on the floor
  /// Dim light: the HSV ranges' V floor drops to this share of the scene's bright level (its
  /// 90th-percentile V), never below min_value, so a can in a dim room still segments.
  double relative_value_floor = 0.3;
  int min_value = 12;
  double white_patch_share = 0.05;  ///< brightest pixels that estimate the illuminant
  double max_white_gain = 3.0;
  double cut_margin =
      0.03;  ///< metres nearer than a blob's edge that makes a neighbour an occluder
  double axis_elongation = 1.5;  ///< canAxis: a surface this elongated shows the axis's length
};

/// The pixel stride, in both u and v, that samples a blob of `pixels` down to at most
/// `max_points`: the smallest s with pixels / s^2 <= max_points (1 for a small blob).
int sampleStride(std::size_t pixels, std::size_t max_points);

/// Pinhole intrinsics of the aligned colour/depth pair.
struct CameraModel {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
};

/// One detected container, in the camera's optical frame.
struct Detection {
  std::string class_name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< on the can's axis
  double diameter = 0.0;                               ///< the blob's narrower uncut extent, metres
  double confidence = 0.0;
  std::size_t pixels = 0;  ///< of the blob, for merging the parts of one can
  /// The direction of the can's axis (unit, no head) estimated from its visible surface
  /// (canAxis); zero when unknown.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
};

/// Which sides of a blob are cut off by the image border or by something nearer the camera
/// (an occluder): there the blob shows less than the can.
struct BlobCuts {
  bool left = false, right = false, top = false, bottom = false;
  bool horizontal() const { return left || right; }
  bool vertical() const { return top || bottom; }
};

/// The class of that name in the table, or nullptr.
const ColourClass* findClass(const DetectorConfig& config, const std::string& name);

/// Read the class table. Throws std::runtime_error naming the key.
DetectorConfig loadDetectorConfig(const std::string& path);

/// The optical-frame point at pixel (u, v) and depth z.
Eigen::Vector3d backProject(double u, double v, double z, const CameraModel& camera);

/// Whether a point in the optical frame projects into the image, within range.
bool inFrustum(const Eigen::Vector3d& p, const CameraModel& camera, double min_depth,
               double max_depth);

/// Whether a detection's axis point (base frame, z up from the floor) is low enough to be a
/// container standing or lying on the floor, not one held in the gripper.
bool onFloor(const Eigen::Vector3d& in_base, double max_height);

/// The value below which `quantile` of an 8-bit single-channel image's pixels lie (only those
/// where `mask` is set, if it is not empty).
double percentileOf(const cv::Mat& values, double quantile, const cv::Mat& mask);

/// White balance by the white-patch rule on the scene's neutral surfaces: the illuminant is
/// the mean colour of the brightest `share` (by their largest channel) of the less saturated
/// half of the pixels, and each weaker channel is raised to match the strongest, by at most
/// `max_gain`. A warm room then no longer turns a brown object red; under white light, or in
/// a scene of grey and saturated colours, the gains stay near 1.
cv::Vec3d whitePatchGains(const cv::Mat& bgr, double share, double max_gain);

/// The V floor to segment with: the configured one, lowered in a dim scene to `relative` of
/// its bright level, never below `minimum`.
int adaptiveValueFloor(int configured, double bright_level, double relative, int minimum);

/// The 90th-percentile V of an HSV image: how bright its well-lit surfaces are.
double brightLevel(const cv::Mat& hsv);

/// Which sides of `blob` (a mask, its bounding box `box`) are cut: a side is cut where at
/// least a third of its edge pixels have, two pixels further out, the image border or a depth
/// nearer than the edge pixel's by more than `margin`.
BlobCuts blobCuts(const cv::Mat& blob, const cv::Rect& box, const cv::Mat& depth_m, double margin);

/// Whether a blob's metric extents (width and height in the image, metres at its depth) fit a
/// can of `cls` standing or lying, within `tolerance`: no side longer than its height plus
/// its diameter; its narrower side about a diameter. A cut side only bounds from below, so
/// with the width cut (a can behind an edge) the height must be at least about a diameter,
/// with the height cut the width must; with both cut too little is left to judge.
bool sizeFits(double width, double height, const BlobCuts& cuts, const ColourClass& cls,
              double tolerance);

/// The can's axis point from the centroid of its visible front surface: that surface lies on
/// average pi/4 of the radius nearer the camera than the axis (the mean of sqrt(r^2 - x^2)
/// over the width), so the axis is that much further along the viewing ray.
Eigen::Vector3d axisBehindSurface(const Eigen::Vector3d& surface, double radius);

/// The direction of a can's axis from the covariance of its visible surface points: along
/// the longest extent when the surface is elongated (its largest eigenvalue at least
/// `elongation` times the next: a can seen from the side, 0.12 m long against 0.066 m
/// across), else along the flattest direction, the normal of the round end that a lying can
/// seen end on shows the camera.
Eigen::Vector3d canAxis(const Eigen::Matrix3d& covariance, double elongation);

/// The yaw of a can's axis while it lies on its side, from that axis and the height of its
/// axis point above the floor (both in a frame with z up from the floor): lying when the axis
/// is within 45 degrees of horizontal and the axis point is nearer the floor than halfway
/// between a lying can's (half its diameter) and a standing one's (half its height). A
/// standing can cut off at the top or bottom can show a flat patch whose axis looks
/// horizontal; its axis point stays high. nullopt while it stands or the axis is unknown.
std::optional<double> lyingAxisYaw(const Eigen::Vector3d& axis, double axis_height,
                                   const ColourClass& cls);

/// A container's orientation as adm/Observation carries it, its axis as the z axis: the
/// identity while it stands; lying, a quarter turn about y (z onto x), then `lying_yaw` about z.
Eigen::Quaterniond containerOrientation(const std::optional<double>& lying_yaw);

/// One detection per can: detections of a class whose axis points lie within one diameter of
/// each other are parts of one can (split by a highlight, a shadow or a thin occluder) and
/// become one, at their pixel-weighted mean, with the larger confidence.
std::vector<Detection> mergeParts(std::vector<Detection> detections,
                                  const std::vector<ColourClass>& classes);

/// Confidence from blob quality (how disc- or box-like the blob is) and depth validity.
double detectionConfidence(double fill, double valid_depth_ratio);

/// HSV segmentation, depth back-projection, outlier removal and centroid. Blobs of the
/// right colour but the wrong size, or without valid depth, are rejected with a reason.
/// `depth_m` is CV_32FC1 in metres, aligned to `bgr`.
/// One connected region of a class's colour.
struct ColourBlob {
  const ColourClass* cls = nullptr;
  std::vector<cv::Point> contour;
  double area = 0.0;     ///< of the contour, pixels
  cv::Point2d centroid;  ///< of the contour (its moments)
  cv::Rect box;
};

/// The colour segmentation, tello_bridge's detect_blobs's too: white balance (white patch),
/// each class's HSV ranges with the V floor lowered in a dim scene, the outer contours of at
/// least config.min_area, class by class in the config's order. Both are held to the vectors
/// of test/fixtures/segmentation.
std::vector<ColourBlob> segment(const cv::Mat& bgr, const DetectorConfig& config);

std::vector<Detection> detect(const cv::Mat& bgr, const cv::Mat& depth_m, const CameraModel& camera,
                              const DetectorConfig& config, std::vector<std::string>* rejections);

}  // namespace adm::perception
