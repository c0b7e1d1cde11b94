// Loopback latency of memory_server: from an ObservationArray published to its change set
// received, at a fixed input rate. Prints p50 / p99 / max and exits.
// Run: roslaunch adm bench_memory_latency.launch
#include <adm/MemoryChange.h>
#include <adm/ObservationArray.h>
#include <ros/ros.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <vector>

namespace {

class LatencyBench {
 public:
  explicit LatencyBench(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    pnh.param("rate", rate_, 1000.0);
    pnh.param("duration", duration_, 10.0);
    pnh.param("warmup", warmup_, 1.0);
    pnh.param("entities", entities_, 100);
    pub_ = nh.advertise<adm::ObservationArray>("observations/onboard", 1000);
    sub_ = nh.subscribe("memory/changes", 1000, &LatencyBench::onChange, this,
                        ros::TransportHints().tcpNoDelay());
  }

  int run() {
    while (ros::ok() && (pub_.getNumSubscribers() == 0 || sub_.getNumPublishers() == 0)) {
      ros::Duration(0.05).sleep();
    }
    ros::Duration(0.5).sleep();
    ros::Rate rate(rate_);
    const ros::Time start = ros::Time::now();
    measure_after_ = start + ros::Duration(warmup_);
    std::size_t k = 0;
    while (ros::ok() && ros::Time::now() - start < ros::Duration(warmup_ + duration_)) {
      pub_.publish(next(k++));
      rate.sleep();
    }
    ros::Duration(0.5).sleep();
    return report(k);
  }

 private:
  /// A verified onboard report that moves one entity by 0.2 m, so each one is a change.
  adm::ObservationArray next(std::size_t k) const {
    adm::ObservationArray msg;
    msg.header.stamp = ros::Time::now();
    adm::Observation obs;
    obs.class_name = "red_can";
    obs.pose.header = msg.header;
    obs.pose.header.frame_id = "map";
    const auto entity = static_cast<int>(k % static_cast<std::size_t>(entities_));
    const auto lap = (k / static_cast<std::size_t>(entities_)) % 2;
    obs.pose.pose.position.x = 2.0 * entity + 0.2 * static_cast<double>(lap);
    obs.pose.pose.orientation.w = 1.0;
    obs.confidence = 0.9F;
    obs.source = "onboard";
    obs.sensor_id = "bench";
    msg.observations.push_back(obs);
    return msg;
  }

  void onChange(const adm::MemoryChange::ConstPtr& msg) {
    const ros::Time now = ros::Time::now();
    if (msg->evidence_stamp < measure_after_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    latencies_ms_.push_back((now - msg->evidence_stamp).toSec() * 1e3);
  }

  int report(std::size_t published) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (latencies_ms_.empty()) {
      std::fprintf(stderr, "no change sets received\n");
      return 1;
    }
    std::sort(latencies_ms_.begin(), latencies_ms_.end());
    auto pct = [this](double p) {
      return latencies_ms_[static_cast<std::size_t>(p *
                                                    static_cast<double>(latencies_ms_.size() - 1))];
    };
    std::printf(
        "memory_server loopback latency, observation published -> change set received\n"
        "  input rate %.0f Hz, %zu published, %zu measured after %.1f s warm-up\n"
        "  p50 %.3f ms   p99 %.3f ms   max %.3f ms\n",
        rate_, published, latencies_ms_.size(), warmup_, pct(0.50), pct(0.99),
        latencies_ms_.back());
    std::fflush(stdout);
    return 0;
  }

  double rate_ = 1000.0;
  double duration_ = 10.0;
  double warmup_ = 1.0;
  int entities_ = 100;
  ros::Time measure_after_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::vector<double> latencies_ms_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "memory_latency_bench");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  LatencyBench bench(nh, pnh);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int code = bench.run();
  ros::shutdown();
  return code;
}
