#include "adm/perception/detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <pcl/common/centroid.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <yaml-cpp/yaml.h>
#include <Eigen/Eigenvalues>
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
  if (root["relative_value_floor"])
    config.relative_value_floor = root["relative_value_floor"].as<double>();
  if (root["min_value"]) config.min_value = root["min_value"].as<int>();
  if (root["white_patch_share"]) config.white_patch_share = root["white_patch_share"].as<double>();
  if (root["max_white_gain"]) config.max_white_gain = root["max_white_gain"].as<double>();
  if (root["min_area_onboard"]) config.min_area = root["min_area_onboard"].as<double>();
  if (root["absence_match_radius"])
    config.absence.match_radius = root["absence_match_radius"].as<double>();
  if (root["absence_confidence"])
    config.absence.confidence = root["absence_confidence"].as<double>();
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

bool onFloor(const Eigen::Vector3d& in_base, double max_height) {
  return in_base.z() <= max_height;
}

double percentileOf(const cv::Mat& values, double quantile, const cv::Mat& mask) {
  int histogram[256] = {0};
  int count = 0;
  for (int v = 0; v < values.rows; ++v) {
    const auto* row = values.ptr<std::uint8_t>(v);
    const auto* keep = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < values.cols; ++u) {
      if (keep != nullptr && keep[u] == 0) continue;
      ++histogram[row[u]];
      ++count;
    }
  }
  const double wanted = quantile * count;
  double seen = 0;
  for (int value = 0; value < 256; ++value) {
    seen += histogram[value];
    if (count > 0 && seen >= wanted) return value;
  }
  return 255;
}

cv::Vec3d whitePatchGains(const cv::Mat& bgr, double share, double max_gain) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  std::vector<cv::Mat> channels;
  cv::split(hsv, channels);
  const cv::Mat& saturation = channels[1];
  const cv::Mat& value = channels[2];  // the largest channel
  // Candidates for white: the less colourful half of the scene (a warm room tints its white
  // surfaces too, but never as much as a red can).
  const cv::Mat neutral = saturation <= percentileOf(saturation, 0.5, cv::Mat());
  const cv::Mat brightest = neutral & (value >= percentileOf(value, 1.0 - share, neutral));
  const cv::Scalar illuminant = cv::mean(bgr, brightest);
  const double strongest = std::max({illuminant[0], illuminant[1], illuminant[2]});
  cv::Vec3d gains(1, 1, 1);
  if (strongest <= 0) return gains;
  for (int c = 0; c < 3; ++c)
    gains[c] = illuminant[c] > 0 ? std::min(max_gain, strongest / illuminant[c]) : max_gain;
  return gains;
}

int adaptiveValueFloor(int configured, double bright_level, double relative, int minimum) {
  const int dimmed = static_cast<int>(std::lround(relative * bright_level));
  return std::min(configured, std::max(minimum, dimmed));
}

double brightLevel(const cv::Mat& hsv) {
  cv::Mat value;
  cv::extractChannel(hsv, value, 2);
  return percentileOf(value, 0.9, cv::Mat());
}

namespace {

/// Along the rows of `box`: how many rows hold blob pixels, and of those how many have their
/// first (last) blob pixel next to the border or something nearer than itself, kStep pixels
/// further out. blobCuts runs it on the transposed images for the columns.
struct RowCuts {
  int rows = 0, first = 0, last = 0;
};

RowCuts rowCuts(const cv::Mat& blob, const cv::Rect& box, const cv::Mat& depth_m, double margin) {
  constexpr int kStep = 2;  // pixels beyond the edge: past anti-aliasing and mixed depth
  auto cut_at = [&](int u, int v, int du) {
    const int uo = u + kStep * du;
    if (uo < 0 || uo >= depth_m.cols) return true;
    const float edge = depth_m.at<float>(v, u), outside = depth_m.at<float>(v, uo);
    return std::isfinite(edge) && std::isfinite(outside) && outside > 0.0F && edge > 0.0F &&
           outside < edge - margin;
  };
  RowCuts cuts;
  for (int v = box.y; v < box.y + box.height; ++v) {
    int first = -1, last = -1;
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (blob.at<std::uint8_t>(v, u) == 0) continue;
      if (first < 0) first = u;
      last = u;
    }
    if (first < 0) continue;
    ++cuts.rows;
    cuts.first += cut_at(first, v, -1);
    cuts.last += cut_at(last, v, 1);
  }
  return cuts;
}

}  // namespace

BlobCuts blobCuts(const cv::Mat& blob, const cv::Rect& box, const cv::Mat& depth_m, double margin) {
  const RowCuts rows = rowCuts(blob, box, depth_m, margin);
  const RowCuts columns =
      rowCuts(blob.t(), cv::Rect(box.y, box.x, box.height, box.width), depth_m.t(), margin);
  auto mostly = [](int cut, int of) { return of > 0 && 3 * cut >= of; };
  return {mostly(rows.first, rows.rows), mostly(rows.last, rows.rows),
          mostly(columns.first, columns.rows), mostly(columns.last, columns.rows)};
}

bool sizeFits(double width, double height, const BlobCuts& cuts, const ColourClass& cls,
              double tolerance) {
  const double longest = (cls.height + cls.diameter) * (1.0 + tolerance);
  const double low = cls.diameter * (1.0 - tolerance), high = cls.diameter * (1.0 + tolerance);
  if (width > longest || height > longest) return false;
  if (cuts.horizontal() && cuts.vertical()) return false;
  if (cuts.horizontal()) return height >= low;
  if (cuts.vertical()) return width >= low;
  const double narrower = std::min(width, height);
  return narrower >= low && narrower <= high;
}

Eigen::Vector3d axisBehindSurface(const Eigen::Vector3d& surface, double radius) {
  return surface + surface.normalized() * (M_PI / 4.0 * radius);
}

std::vector<Detection> mergeParts(std::vector<Detection> detections,
                                  const std::vector<ColourClass>& classes) {
  auto diameter_of = [&classes](const std::string& name) {
    for (const auto& c : classes)
      if (c.name == name) return c.diameter;
    return 0.0;
  };
  std::vector<Detection> merged;
  for (auto& d : detections) {
    auto part_of = std::find_if(merged.begin(), merged.end(), [&](const Detection& m) {
      return m.class_name == d.class_name &&
             (m.position - d.position).norm() < diameter_of(d.class_name);
    });
    if (part_of == merged.end()) {
      merged.push_back(d);
      continue;
    }
    const double total = static_cast<double>(part_of->pixels + d.pixels);
    part_of->position = (part_of->position * static_cast<double>(part_of->pixels) +
                         d.position * static_cast<double>(d.pixels)) /
                        std::max(1.0, total);
    part_of->diameter = std::max(part_of->diameter, d.diameter);
    part_of->confidence = std::max(part_of->confidence, d.confidence);
    if (d.pixels > part_of->pixels) part_of->axis = d.axis;  // the larger part shows more of it
    part_of->pixels += d.pixels;
  }
  return merged;
}

const ColourClass* findClass(const DetectorConfig& config, const std::string& name) {
  for (const auto& c : config.classes)
    if (c.name == name) return &c;
  return nullptr;
}

Eigen::Vector3d canAxis(const Eigen::Matrix3d& covariance, double elongation) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d& values = solver.eigenvalues();  // ascending
  if (values[2] >= elongation * values[1]) return solver.eigenvectors().col(2);
  return solver.eigenvectors().col(0);
}

std::optional<double> lyingAxisYaw(const Eigen::Vector3d& axis, double axis_height,
                                   const ColourClass& cls) {
  if (axis.norm() < 1e-9) return std::nullopt;
  const Eigen::Vector3d unit = axis.normalized();
  const double halfway = (cls.diameter / 2.0 + cls.height / 2.0) / 2.0;
  if (std::abs(unit.z()) >= std::sqrt(0.5) || axis_height >= halfway) return std::nullopt;
  return std::atan2(unit.y(), unit.x());
}

Eigen::Quaterniond containerOrientation(const std::optional<double>& lying_yaw) {
  if (!lying_yaw) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(*lying_yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitY()));
}

double detectionConfidence(double fill, double valid_depth_ratio) {
  return std::clamp(0.3 + 0.35 * fill + 0.33 * valid_depth_ratio, 0.0, 0.98);
}

int sampleStride(std::size_t pixels, std::size_t max_points) {
  int stride = 1;
  while (max_points > 0 && pixels > max_points * static_cast<std::size_t>(stride * stride)) {
    ++stride;
  }
  return stride;
}

std::vector<ColourBlob> segment(const cv::Mat& bgr, const DetectorConfig& config) {
  std::vector<ColourBlob> blobs;
  cv::Mat balanced, hsv_image;
  const cv::Vec3d gains = whitePatchGains(bgr, config.white_patch_share, config.max_white_gain);
  bgr.convertTo(balanced, CV_32FC3);
  balanced = balanced.mul(cv::Scalar(gains[0], gains[1], gains[2]));
  balanced.convertTo(balanced, CV_8UC3);  // saturates at 255
  cv::cvtColor(balanced, hsv_image, cv::COLOR_BGR2HSV);
  const double bright = brightLevel(hsv_image);
  for (const auto& cls : config.classes) {
    cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8UC1), part;
    for (auto [low, high] : cls.hsv_ranges) {
      low[2] = adaptiveValueFloor(static_cast<int>(low[2]), bright, config.relative_value_floor,
                                  config.min_value);
      cv::inRange(hsv_image, low, high, part);
      mask |= part;
    }
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    for (auto& contour : contours) {
      const double area = cv::contourArea(contour);
      if (area < config.min_area) continue;
      const cv::Moments m = cv::moments(contour);
      ColourBlob blob{&cls, {}, area, {m.m10 / m.m00, m.m01 / m.m00}, cv::boundingRect(contour)};
      blob.contour = std::move(contour);
      blobs.push_back(std::move(blob));
    }
  }
  return blobs;
}

std::vector<Detection> detect(const cv::Mat& bgr, const cv::Mat& depth_m, const CameraModel& camera,
                              const DetectorConfig& config, std::vector<std::string>* rejections) {
  auto reject = [rejections](const std::string& reason) {
    if (rejections != nullptr) rejections->push_back(reason);
  };
  std::vector<Detection> out;
  for (const ColourBlob& found : segment(bgr, config)) {
    const ColourClass& cls = *found.cls;
    const std::vector<cv::Point>& contour = found.contour;
    const double area = found.area;
    const cv::Rect box = found.box;
    cv::Mat blob = cv::Mat::zeros(bgr.size(), CV_8UC1);
    cv::drawContours(blob, std::vector<std::vector<cv::Point>>{contour}, 0, cv::Scalar(255),
                     cv::FILLED);
    const auto pixels = static_cast<std::size_t>(cv::countNonZero(blob(box)));
    const int stride = sampleStride(pixels, config.max_blob_points);
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    std::size_t sampled = 0;
    for (int v = box.y; v < box.y + box.height; v += stride) {
      for (int u = box.x; u < box.x + box.width; u += stride) {
        if (blob.at<std::uint8_t>(v, u) == 0) continue;
        ++sampled;
        const float z = depth_m.at<float>(v, u);
        if (!std::isfinite(z) || z < config.min_depth || z > config.max_depth) continue;
        const Eigen::Vector3d p = backProject(u, v, z, camera);
        cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                       static_cast<float>(p.z())));
      }
    }
    const double valid = sampled == 0 ? 0.0 : static_cast<double>(cloud->size()) / sampled;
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
    Eigen::Matrix3f covariance;
    pcl::computeCovarianceMatrixNormalized(inliers, centroid, covariance);
    const Eigen::Vector3d surface = centroid.head<3>().cast<double>();
    const double width = box.width * surface.z() / camera.fx;
    const double height = box.height * surface.z() / camera.fy;
    const BlobCuts cuts = blobCuts(blob, box, depth_m, config.cut_margin);
    if (!sizeFits(width, height, cuts, cls, config.size_tolerance)) {
      reject("wrong_size");
      continue;
    }
    const double seen = cuts.horizontal() ? height
                        : cuts.vertical() ? width
                                          : std::min(width, height);
    const double fill = area / std::max(1.0, static_cast<double>(box.area()));
    out.push_back({cls.name, axisBehindSurface(surface, cls.diameter / 2.0), seen,
                   detectionConfidence(fill, valid), pixels,
                   canAxis(covariance.cast<double>(), config.axis_elongation)});
  }
  return mergeParts(std::move(out), config.classes);
}

}  // namespace adm::perception
