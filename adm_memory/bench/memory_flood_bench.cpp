// memory_server under a flood: ObservationArrays published as fast as one core can, with
// header.seq set, then the server's own counters read from /diagnostics. Prints messages and
// observations per second taken, messages dropped and counted (seq gaps), and messages lost
// without a count (must be 0). Run: roslaunch adm bench_memory_flood.launch
#include <adm/ObservationArray.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>

#include <cstdio>
#include <map>
#include <mutex>
#include <string>

namespace {

class FloodBench {
 public:
  FloodBench(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    pnh.param("array_size", array_size_, 1);
    pnh.param("duration", duration_, 5.0);
    pub_ = nh.advertise<adm::ObservationArray>("observations/onboard", 1000);
    sub_ = nh.subscribe("/diagnostics", 10, &FloodBench::onDiagnostics, this);
  }

  int run() {
    while (ros::ok() && (pub_.getNumSubscribers() == 0 || counter("observation messages") < 0)) {
      ros::Duration(0.05).sleep();
    }
    const long long received_before = counter("observation messages");
    const long long dropped_before = counter("dropped messages");
    const ros::WallTime start = ros::WallTime::now();
    std::uint32_t seq = 0;
    while (ros::ok() && (ros::WallTime::now() - start).toSec() < duration_) {
      adm::ObservationArray msg = next(seq);
      msg.header.seq = ++seq;  // roscpp leaves seq to the node
      pub_.publish(msg);
    }
    const double elapsed = (ros::WallTime::now() - start).toSec();
    // Let the server drain its queue and report.
    long long received = 0, dropped = 0;
    for (int i = 0; i < 100 && ros::ok(); ++i) {
      ros::Duration(0.1).sleep();
      received = counter("observation messages") - received_before;
      dropped = counter("dropped messages") - dropped_before;
      if (received + dropped >= seq && i > 20) break;
    }
    const long long uncounted = static_cast<long long>(seq) - received - dropped;
    std::printf(
        "memory_server flood, arrays of %d: published %u messages (%.0f/s, %.0f observations/s); "
        "taken %lld (%.0f/s, %.0f observations/s); dropped and counted %lld; uncounted %lld\n",
        array_size_, seq, seq / elapsed, seq * array_size_ / elapsed, received, received / elapsed,
        received * array_size_ / elapsed, dropped, uncounted);
    return uncounted == 0 ? 0 : 1;
  }

 private:
  adm::ObservationArray next(std::uint32_t k) const {
    adm::ObservationArray msg;
    msg.header.stamp = ros::Time::now();
    for (int i = 0; i < array_size_; ++i) {
      adm::Observation obs;
      obs.class_name = (k + i) % 2 ? "red_can" : "blue_can";
      obs.pose.header.stamp = msg.header.stamp;
      obs.pose.header.frame_id = "map";
      const int cell = static_cast<int>((k * 7 + i) % 100);
      obs.pose.pose.position.x = -0.5 + 0.45 * (cell % 10);
      obs.pose.pose.position.y = -2.0 + 0.45 * (cell / 10);
      obs.pose.pose.orientation.w = 1.0;
      obs.confidence = 0.9F;
      obs.source = "onboard";
      obs.sensor_id = "flood";
      msg.observations.push_back(obs);
    }
    return msg;
  }

  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
    for (const auto& status : msg->status) {
      if (status.name.find("memory") == std::string::npos) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& kv : status.values) {
        if (kv.key == "observation messages" || kv.key == "dropped messages") {
          counters_[kv.key] = std::stoll(kv.value);
        }
      }
    }
  }

  long long counter(const std::string& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = counters_.find(key);
    return found == counters_.end() ? -1 : found->second;
  }

  int array_size_ = 1;
  double duration_ = 5.0;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::map<std::string, long long> counters_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "memory_flood_bench");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  FloodBench bench(nh, pnh);
  const int status = bench.run();
  ros::shutdown();
  return status;
}
