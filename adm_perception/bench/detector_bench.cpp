// Time per 640x480 RGB-D frame of the onboard detector (one core): segmentation, depth
// back-projection, outlier removal and centroid for three cans.
// Run: rosrun adm adm_perception_bench
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "adm/perception/detector.hpp"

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

}  // namespace

BENCHMARK_MAIN();
