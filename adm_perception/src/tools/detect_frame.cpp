// detect_frame: onboard_detector's core on one saved frame, without ROS. For scene tests
// (test/twin renders a scene in the twin and checks what the detector makes of it) and for
// looking at a recorded frame by hand.
//
//   detect_frame CLASSES.yaml FX FY CX CY COLOUR.png DEPTH.png
//                [--world-from-camera R00 R01 R02 R10 R11 R12 R20 R21 R22 TX TY TZ
//                 --candidate CLASS X Y ... --prior DEPTH.png R(9) T(3) ...]
//
// COLOUR is any 8-bit colour image OpenCV reads; DEPTH is 16-bit, millimetres, aligned to
// it (realsense2_camera's aligned_depth_to_color). Prints one JSON object:
// {"detections": [{"class", "position": [x, y, z] (optical frame, m), "diameter",
// "confidence"}], "rejections": [reason, ...], "absence": [{"class", "x", "y",
// "seen_empty", "voxels", "unknown", "occupied"}]}. With the camera's pose in a z-up world
// frame, each candidate (a can of CLASS standing on the floor at X, Y) is judged as
// onboard_detector judges a memory candidate for a verified absence, on a SeenSpace of the
// --prior depth frames (same intrinsics, each with its camera pose, taken before this one, in
// order) and this frame. Exit status 2 on bad arguments or files.
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include <sys/stat.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "adm/perception/detector.hpp"
#include "adm/perception/seen_space.hpp"

namespace {

/// Only a regular file: a FIFO would block the read, and a device such as /dev/zero never ends.
const char* regularFile(const char* path) {
  struct stat info {};
  if (::stat(path, &info) != 0) throw std::runtime_error(std::string(path) + ": no such file");
  if (!S_ISREG(info.st_mode)) throw std::runtime_error(std::string(path) + ": not a regular file");
  return path;
}

double number(const char* text, const char* what) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0')
    throw std::invalid_argument(std::string(what) + " is not a number");
  return value;
}

/// A camera pose given as R (row by row) and T at argv[first..first + 11].
Eigen::Isometry3d poseAt(char** argv, int first) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 9; ++k) pose.linear()(k / 3, k % 3) = number(argv[first + k], "R");
  for (int k = 0; k < 3; ++k) pose.translation()[k] = number(argv[first + 9 + k], "T");
  return pose;
}

/// A 16-bit depth image in millimetres, as metres.
cv::Mat depthMetres(const char* path) {
  const cv::Mat depth_mm = cv::imread(regularFile(path), cv::IMREAD_ANYDEPTH);
  if (depth_mm.empty() || depth_mm.type() != CV_16UC1)
    throw std::runtime_error(std::string(path) + ": not a 16-bit depth image");
  cv::Mat depth_m;
  depth_mm.convertTo(depth_m, CV_32FC1, 0.001);
  return depth_m;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace adm::perception;
  if (argc < 8) {
    std::cerr << "usage: detect_frame CLASSES.yaml FX FY CX CY COLOUR.png DEPTH.png "
                 "[--world-from-camera R(9) T(3) --candidate CLASS X Y ...]\n";
    return 2;
  }
  try {
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    bool posed = false;
    struct Candidate {
      std::string cls;
      double x, y;
    };
    std::vector<Candidate> candidates;
    std::vector<std::pair<cv::Mat, Eigen::Isometry3d>> priors;
    for (int i = 8; i < argc;) {
      const std::string option = argv[i];
      if (option == "--world-from-camera" && i + 12 < argc) {
        world_from_camera = poseAt(argv, i + 1);
        posed = true;
        i += 13;
      } else if (option == "--prior" && i + 13 < argc) {
        priors.emplace_back(depthMetres(argv[i + 1]), poseAt(argv, i + 2));
        i += 14;
      } else if (option == "--candidate" && i + 3 < argc) {
        candidates.push_back({argv[i + 1], number(argv[i + 2], "X"), number(argv[i + 3], "Y")});
        i += 4;
      } else {
        throw std::invalid_argument("unknown or incomplete option " + option);
      }
    }
    if ((!candidates.empty() || !priors.empty()) && !posed)
      throw std::invalid_argument("--candidate and --prior need --world-from-camera");
    const DetectorConfig config = loadDetectorConfig(regularFile(argv[1]));
    const cv::Mat bgr = cv::imread(regularFile(argv[6]), cv::IMREAD_COLOR);
    const cv::Mat depth_m = depthMetres(argv[7]);
    if (bgr.empty()) throw std::runtime_error(std::string(argv[6]) + ": not an image");
    if (bgr.size() != depth_m.size())
      throw std::runtime_error("the colour and depth images differ in size");
    for (const auto& prior : priors) {
      if (prior.first.size() != depth_m.size())
        throw std::runtime_error("a prior depth image differs in size from this frame");
    }
    const CameraModel camera{number(argv[2], "FX"),
                             number(argv[3], "FY"),
                             number(argv[4], "CX"),
                             number(argv[5], "CY"),
                             bgr.cols,
                             bgr.rows};
    std::vector<std::string> rejections;
    nlohmann::json out = {{"detections", nlohmann::json::array()}, {"rejections", nullptr}};
    for (const auto& d : detect(bgr, depth_m, camera, config, &rejections)) {
      nlohmann::json seen = {{"class", d.class_name},
                             {"position", {d.position.x(), d.position.y(), d.position.z()}},
                             {"diameter", d.diameter},
                             {"confidence", d.confidence},
                             {"lying_yaw", nullptr}};
      const ColourClass* cls = findClass(config, d.class_name);
      // With the camera's pose in a world whose z is up from the floor: whether it lies.
      if (posed && cls != nullptr) {
        const auto lying = lyingAxisYaw(world_from_camera.linear() * d.axis,
                                        (world_from_camera * d.position).z(), *cls);
        if (lying) seen["lying_yaw"] = *lying;
      }
      out["detections"].push_back(seen);
    }
    out["rejections"] = rejections;
    out["absence"] = nlohmann::json::array();
    const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
    SeenSpace space{SeenSpaceConfig{}};
    double stamp = 0.0;
    for (const auto& [prior_depth, pose] : priors)
      space.insertDepth(prior_depth, camera, pose, ++stamp);
    if (posed) space.insertDepth(depth_m, camera, world_from_camera, ++stamp);
    for (const auto& c : candidates) {
      const ColourClass* cls = findClass(config, c.cls);
      if (cls == nullptr) throw std::invalid_argument("unknown class " + c.cls);
      const Eigen::Vector3d spot(c.x, c.y, 0.0);
      const VolumeEvidence evidence =
          containerVolume(space, spot, cls->diameter / 2.0, cls->height, 0.0);
      const bool in_view =
          inFrustum(camera_from_world * spot, camera, config.min_depth, config.absence_range);
      out["absence"].push_back({{"class", c.cls},
                                {"x", c.x},
                                {"y", c.y},
                                {"seen_empty", in_view && evidence.seenEmpty()},
                                {"voxels", evidence.voxels},
                                {"unknown", evidence.unknown},
                                {"occupied", evidence.occupied}});
    }
    std::cout << out.dump() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "detect_frame: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
