#include "adm/perception/detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <pcl/common/centroid.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <yaml-cpp/yaml.h>
#include <opencv2/imgproc.hpp>

namespace adm::perception {
namespace {

cv::Scalar hsv(const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence() || node.size() != 3)
    throw std::runtime_error(where + " must be [h, s, v]");
  return cv::Scalar(node[0].as<double>(), node[1].as<double>(), node[2].as<double>());
}

}  // namespace

DetectorConfig loadDetectorConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("perception classes: " + path + ": " + e.what());
  }
  DetectorConfig config;
  if (root["size_tolerance"]) config.size_tolerance = root["size_tolerance"].as<double>();
  if (!root["classes"] || !root["classes"].IsSequence()) {
    throw std::runtime_error("perception classes: `classes` must be a list");
  }
  for (const auto& c : root["classes"]) {
    ColourClass cls;
    cls.name = c["name"].as<std::string>();
    for (const char* key : {"hsv", "hsv_wrap"}) {
      if (!c[key]) continue;
      cls.hsv_ranges.emplace_back(hsv(c[key][0], cls.name + "." + key),
                                  hsv(c[key][1], cls.name + "." + key));
    }
    if (cls.hsv_ranges.empty())
      throw std::runtime_error("perception classes: " + cls.name + " needs hsv");
    cls.diameter = c["diameter"].as<double>();
    if (c["height"]) cls.height = c["height"].as<double>();
    config.classes.push_back(cls);
  }
  return config;
}

Eigen::Vector3d backProject(double u, double v, double z, const CameraModel& c) {
  return {(u - c.cx) * z / c.fx, (v - c.cy) * z / c.fy, z};
}

bool inFrustum(const Eigen::Vector3d& p, const CameraModel& c, double min_depth, double max_depth) {
  if (p.z() < min_depth || p.z() > max_depth) return false;
  const double u = c.fx * p.x() / p.z() + c.cx;
  const double v = c.fy * p.y() / p.z() + c.cy;
  return u >= 0 && v >= 0 && u < c.width && v < c.height;
}

std::vector<Eigen::Vector3d> silhouettePoints(const Eigen::Vector3d& base,
                                              const Eigen::Vector3d& eye, double radius,
                                              double height) {
  Eigen::Vector2d sight = (base - eye).head<2>();
  sight = sight.norm() > 1e-9 ? sight.normalized() : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector3d across(-sight.y(), sight.x(), 0.0);
  std::vector<Eigen::Vector3d> points;
  for (const double share : {0.3, 0.6, 0.9}) {
    for (const double side : {-0.8, 0.0, 0.8}) {
      points.push_back(base + Eigen::Vector3d(0, 0, share * height) + side * radius * across);
    }
  }
  return points;
}

bool clearlyEmpty(const std::vector<Eigen::Vector3d>& points, const cv::Mat& depth_m,
                  const CameraModel& camera, double min_depth, double max_range, double margin) {
  for (const auto& p : points) {
    if (!inFrustum(p, camera, min_depth, max_range)) return false;
    const int u = static_cast<int>(camera.fx * p.x() / p.z() + camera.cx);
    const int v = static_cast<int>(camera.fy * p.y() / p.z() + camera.cy);
    if (u >= depth_m.cols || v >= depth_m.rows) return false;
    const float d = depth_m.at<float>(v, u);
    if (!std::isfinite(d) || d <= 0.0F || d <= p.z() + margin) return false;
  }
  return !points.empty();
}

bool onFloor(const Eigen::Vector3d& in_base, double max_height) {
  return in_base.z() <= max_height;
}

double detectionConfidence(double fill, double valid_depth_ratio) {
  return std::clamp(0.3 + 0.35 * fill + 0.33 * valid_depth_ratio, 0.0, 0.98);
}

std::vector<Detection> detect(const cv::Mat& bgr, const cv::Mat& depth_m, const CameraModel& camera,
                              const DetectorConfig& config, std::vector<std::string>* rejections) {
  auto reject = [rejections](const std::string& reason) {
    if (rejections != nullptr) rejections->push_back(reason);
  };
  std::vector<Detection> out;
  cv::Mat hsv_image;
  cv::cvtColor(bgr, hsv_image, cv::COLOR_BGR2HSV);
  for (const auto& cls : config.classes) {
    cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8UC1), part;
    for (const auto& [low, high] : cls.hsv_ranges) {
      cv::inRange(hsv_image, low, high, part);
      mask |= part;
    }
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    for (const auto& contour : contours) {
      const double area = cv::contourArea(contour);
      if (area < config.min_area) continue;
      const cv::Rect box = cv::boundingRect(contour);
      cv::Mat blob = cv::Mat::zeros(bgr.size(), CV_8UC1);
      cv::drawContours(blob, std::vector<std::vector<cv::Point>>{contour}, 0, cv::Scalar(255),
                       cv::FILLED);
      pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
      std::size_t pixels = 0;
      for (int v = box.y; v < box.y + box.height; ++v) {
        for (int u = box.x; u < box.x + box.width; ++u) {
          if (blob.at<std::uint8_t>(v, u) == 0) continue;
          ++pixels;
          const float z = depth_m.at<float>(v, u);
          if (!std::isfinite(z) || z < config.min_depth || z > config.max_depth) continue;
          const Eigen::Vector3d p = backProject(u, v, z, camera);
          cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                         static_cast<float>(p.z())));
        }
      }
      const double valid = pixels == 0 ? 0.0 : static_cast<double>(cloud->size()) / pixels;
      if (cloud->size() < 10 || valid < 0.3) {
        reject("no_valid_depth");
        continue;
      }
      pcl::PointCloud<pcl::PointXYZ> inliers;
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter;
      filter.setInputCloud(cloud);
      filter.setMeanK(config.outlier_neighbours);
      filter.setStddevMulThresh(config.outlier_stddev);
      filter.filter(inliers);
      Eigen::Vector4f centroid;
      if (inliers.empty() || pcl::compute3DCentroid(inliers, centroid) == 0) {
        reject("no_valid_depth");
        continue;
      }
      const Eigen::Vector3d surface = centroid.head<3>().cast<double>();
      const double diameter = box.width * surface.z() / camera.fx;
      if (std::abs(diameter / cls.diameter - 1.0) > config.size_tolerance) {
        reject("wrong_size");
        continue;
      }
      // The camera sees the front of the can: its axis lies half a diameter further along
      // the viewing ray.
      const Eigen::Vector3d axis = surface + surface.normalized() * (diameter / 2.0);
      const double fill = area / std::max(1.0, static_cast<double>(box.area()));
      out.push_back({cls.name, axis, diameter, detectionConfidence(fill, valid)});
    }
  }
  return out;
}

}  // namespace adm::perception
