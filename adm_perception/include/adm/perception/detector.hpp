#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace adm::perception {

/// A container colour class (config/perception_classes.yaml).
struct ColourClass {
  std::string name;
  std::vector<std::pair<cv::Scalar, cv::Scalar>> hsv_ranges;  ///< OpenCV HSV, inclusive
  double diameter = 0.066;                                    ///< metres
};

struct DetectorConfig {
  std::vector<ColourClass> classes;
  double size_tolerance = 0.5;  ///< relative diameter error accepted
  double min_area = 30.0;       ///< pixels
  double min_depth = 0.15;      ///< metres: the D435i's minimum range
  double max_depth = 3.0;
  int outlier_neighbours = 20;  ///< PCL statistical outlier removal
  double outlier_stddev = 1.0;
  double absence_range = 2.0;  ///< candidates farther away are not judged absent
  double occlusion_margin = 0.05;
};

/// Pinhole intrinsics of the aligned colour/depth pair.
struct CameraModel {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
};

/// One detected container, in the camera's optical frame.
struct Detection {
  std::string class_name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< on the can's axis
  double diameter = 0.0;
  double confidence = 0.0;
};

/// Read the class table. Throws std::runtime_error naming the key.
DetectorConfig loadDetectorConfig(const std::string& path);

/// The optical-frame point at pixel (u, v) and depth z.
Eigen::Vector3d backProject(double u, double v, double z, const CameraModel& camera);

/// Whether a point in the optical frame projects into the image, within range.
bool inFrustum(const Eigen::Vector3d& p, const CameraModel& camera, double min_depth,
               double max_depth);

/// Whether something nearer than p (by margin) covers its pixel in the depth image.
bool occluded(const Eigen::Vector3d& p, const cv::Mat& depth_m, const CameraModel& camera,
              double margin);

/// Confidence from blob quality (how disc- or box-like the blob is) and depth validity.
double detectionConfidence(double fill, double valid_depth_ratio);

/// HSV segmentation, depth back-projection, outlier removal and centroid. Blobs of the
/// right colour but the wrong size, or without valid depth, are rejected with a reason.
/// `depth_m` is CV_32FC1 in metres, aligned to `bgr`.
std::vector<Detection> detect(const cv::Mat& bgr, const cv::Mat& depth_m, const CameraModel& camera,
                              const DetectorConfig& config, std::vector<std::string>* rejections);

}  // namespace adm::perception
