// Time per RGB-D frame of the onboard detector (one core): segmentation, depth
// back-projection, outlier removal and centroid. BM_DetectFrame: three cans 1 m away in a
// 640x480 frame. BM_DetectCloseUp: the wrist Dabai's 640x360 frame at the grasp, one can
// 0.3 m away filling 120 x 220 pixels; its argument is max_blob_points (0: every pixel).
// BM_SeenSpaceInsert: one depth frame into the OctoMap of what the camera saw (the D435i's
// 424x240 and 640x480, the floor seen from 0.3 m up, pitched 30 degrees down, out to 3 m),
// arguments width and voxel edge in mm; it reports the tree's memory after the frame.
// BM_SeenSpaceCylinder: the absence query of one candidate's volume.
// Run: rosrun adm adm_perception_bench
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "adm/perception/detector.hpp"
#include "adm/perception/seen_space.hpp"

namespace {

void BM_DetectFrame(benchmark::State& state) {
  using namespace adm::perception;
  const CameraModel camera{615.0, 615.0, 320.0, 240.0, 640, 480};
  const DetectorConfig config =
      loadDetectorConfig(std::string(ADM_CONFIG_DIR) + "/perception_classes.yaml");
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(110, 110, 110));
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.5F));
  const std::vector<std::pair<cv::Rect, cv::Scalar>> cans{{{150, 200, 40, 75}, {30, 30, 220}},
                                                          {{300, 210, 30, 55}, {220, 80, 30}},
                                                          {{470, 190, 42, 78}, {30, 30, 220}}};
  for (const auto& [box, colour] : cans) {
    cv::rectangle(image, box, colour, cv::FILLED);
    depth(box).setTo(1.0F);
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(detect(image, depth, camera, config, nullptr));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("items_per_second = frames per second");
}
BENCHMARK(BM_DetectFrame)->Unit(benchmark::kMillisecond);

void BM_DetectCloseUp(benchmark::State& state) {
  using namespace adm::perception;
  const CameraModel camera{386.0, 386.0, 320.0, 180.0, 640, 360};
  DetectorConfig config =
      loadDetectorConfig(std::string(ADM_CONFIG_DIR) + "/perception_classes.yaml");
  config.max_blob_points = static_cast<std::size_t>(state.range(0));
  cv::Mat image(360, 640, CV_8UC3, cv::Scalar(110, 110, 110));
  cv::Mat depth(360, 640, CV_32FC1, cv::Scalar(1.5F));
  const cv::Rect can(260, 70, 120, 220);
  cv::rectangle(image, can, cv::Scalar(30, 30, 220), cv::FILLED);
  depth(can).setTo(0.3F);
  for (auto _ : state) {
    benchmark::DoNotOptimize(detect(image, depth, camera, config, nullptr));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("items_per_second = frames per second");
}
BENCHMARK(BM_DetectCloseUp)->Arg(0)->Arg(1500)->Unit(benchmark::kMillisecond);

/// The floor's depth from a camera 0.3 m up, pitched 30 degrees down (optical z forward).
cv::Mat floorDepth(const adm::perception::CameraModel& camera, const Eigen::Isometry3d& pose) {
  cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0F));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = pose.linear() * adm::perception::backProject(u, v, 1.0, camera);
      if (ray.z() >= -1e-6) continue;                      // above the horizon: no return
      const double z = -pose.translation().z() / ray.z();  // depth along the optical axis
      if (z <= 3.0) depth.at<float>(v, u) = static_cast<float>(z);
    }
  }
  return depth;
}

Eigen::Isometry3d pitchedCamera() {
  // Optical frame: x right, y down, z forward; forward along map x, pitched 30 degrees down.
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()) * level;
  pose.translation() = Eigen::Vector3d(0.0, 0.0, 0.3);
  return pose;
}

void BM_SeenSpaceInsert(benchmark::State& state) {
  using namespace adm::perception;
  const int width = static_cast<int>(state.range(0));
  const int height = width == 424 ? 240 : 480;
  const CameraModel camera{width * 0.96, width * 0.96, width / 2.0, height / 2.0, width, height};
  SeenSpaceConfig config;
  config.resolution = static_cast<double>(state.range(1)) / 1000.0;
  const Eigen::Isometry3d pose = pitchedCamera();
  const cv::Mat depth = floorDepth(camera, pose);
  std::size_t memory = 0;
  for (auto _ : state) {
    state.PauseTiming();
    SeenSpace space(config);
    state.ResumeTiming();
    space.insertDepth(depth, camera, pose, 1.0);
    state.PauseTiming();
    memory = space.tree().memoryUsage();
    state.ResumeTiming();
  }
  state.counters["tree_kB"] = static_cast<double>(memory) / 1024.0;
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("items_per_second = frames per second");
}
BENCHMARK(BM_SeenSpaceInsert)
    ->Args({424, 20})
    ->Args({640, 20})
    ->Args({424, 50})
    ->Args({640, 50})
    ->Unit(benchmark::kMillisecond);

void BM_SeenSpaceCylinder(benchmark::State& state) {
  using namespace adm::perception;
  const CameraModel camera{407.0, 407.0, 212.0, 120.0, 424, 240};
  SeenSpace space{SeenSpaceConfig{}};
  const Eigen::Isometry3d pose = pitchedCamera();
  space.insertDepth(floorDepth(camera, pose), camera, pose, 1.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(space.cylinder({1.0, 0.0, 0.03}, 0.033, 0.09, 0.5));
  }
}
BENCHMARK(BM_SeenSpaceCylinder)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
