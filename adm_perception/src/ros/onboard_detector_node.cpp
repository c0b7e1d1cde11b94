// onboard_detector: RealSense colour + aligned depth -> HSV segmentation -> depth
// back-projection -> PCL outlier removal and centroid -> tf2 to map at the image stamp ->
// observations with source onboard, verified absences of memory candidates in view, and the
// approach targets (every detection, with its class) in the base frame.
#include <adm/EntityRecord.h>
#include <adm/MemorySnapshot.h>
#include <adm/ObservationArray.h>
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <mutex>

#include "adm/memory/ros/status.hpp"
#include "adm/perception/detector.hpp"

namespace adm::perception {
namespace {

Eigen::Isometry3d toEigen(const geometry_msgs::TransformStamped& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y,
                                      t.transform.translation.z);
  out.linear() = Eigen::Quaterniond(t.transform.rotation.w, t.transform.rotation.x,
                                    t.transform.rotation.y, t.transform.rotation.z)
                     .toRotationMatrix();
  return out;
}

}  // namespace

class OnboardDetector {
 public:
  using Policy =
      message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::Image>;

  OnboardDetector(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), tf_listener_(tf_buffer_) {
    std::string classes;
    if (!pnh.getParam("classes", classes))
      throw std::runtime_error("parameter `classes` is missing");
    config_ = loadDetectorConfig(classes);
    pnh.param("map_frame", map_frame_, map_frame_);
    pnh.param("base_frame", base_frame_, base_frame_);
    pnh.param("tf_timeout", tf_timeout_, tf_timeout_);
    pnh.param("depth_scale", depth_scale_, depth_scale_);
    pnh.param("sensor_id", sensor_id_, sensor_id_);
    pnh.param("absence_range", config_.absence_range, config_.absence_range);
    pnh.param("see_through_margin", config_.see_through_margin, config_.see_through_margin);
    pnh.param("max_floor_height", config_.max_floor_height, config_.max_floor_height);
    color_sub_.subscribe(nh_, pnh.param<std::string>("color_topic", "camera/color/image_raw"), 5);
    depth_sub_.subscribe(
        nh_, pnh.param<std::string>("depth_topic", "camera/aligned_depth_to_color/image_raw"), 5);
    sync_ =
        std::make_unique<message_filters::Synchronizer<Policy>>(Policy(10), color_sub_, depth_sub_);
    sync_->registerCallback(&OnboardDetector::onFrames, this);
    info_sub_ =
        nh_.subscribe(pnh.param<std::string>("camera_info_topic", "camera/color/camera_info"), 1,
                      &OnboardDetector::onInfo, this);
    records_sub_ = nh_.subscribe("memory/records", 1, &OnboardDetector::onRecords, this);
    observations_pub_ = nh_.advertise<adm::ObservationArray>("observations/onboard", 10);
    target_pub_ = nh_.advertise<adm::ObservationArray>("perception/targets", 10);
    diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 1);
    timer_ = nh_.createTimer(ros::Duration(1.0), &OnboardDetector::publishDiagnostics, this);
  }

 private:
  void count(const std::string& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_[key];
  }
  void reject(const std::string& reason) {
    count("rejected/" + reason);
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, "perception",
                                   "onboard_detector skipped a frame: " << reason);
  }

  void onInfo(const sensor_msgs::CameraInfo::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    info_ = msg;
  }
  void onRecords(const adm::MemorySnapshot::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    records_ = msg;
  }

  void onFrames(const sensor_msgs::Image::ConstPtr& color,
                const sensor_msgs::Image::ConstPtr& depth) {
    count("frames");
    sensor_msgs::CameraInfo::ConstPtr info;
    adm::MemorySnapshot::ConstPtr records;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      info = info_;
      records = records_;
    }
    if (!info) return reject("no_camera_info");
    if (color->width != depth->width || color->height != depth->height ||
        color->width != info->width || color->height != info->height) {
      return reject("size_mismatch");
    }
    cv::Mat bgr, depth_m;
    try {
      bgr = cv_bridge::toCvShare(color, "bgr8")->image;
      const auto d = cv_bridge::toCvShare(depth);
      if (depth->encoding == "16UC1") {
        d->image.convertTo(depth_m, CV_32FC1, depth_scale_);
      } else if (depth->encoding == "32FC1") {
        depth_m = d->image;
      } else {
        return reject("bad_depth_encoding");
      }
    } catch (const cv_bridge::Exception&) {
      return reject("bad_image");
    }
    if (cv::countNonZero(depth_m > 0.0F) == 0) return reject("empty_depth");
    Eigen::Isometry3d map_from_camera, base_from_camera;
    try {
      map_from_camera = toEigen(tf_buffer_.lookupTransform(
          map_frame_, color->header.frame_id, color->header.stamp, ros::Duration(tf_timeout_)));
      base_from_camera = toEigen(tf_buffer_.lookupTransform(
          base_frame_, color->header.frame_id, color->header.stamp, ros::Duration(tf_timeout_)));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_STREAM_THROTTLE_NAMED(5.0, "perception",
                                     "no camera pose at the image stamp: " << e.what());
      return reject("stale_tf");
    }
    const CameraModel camera{info->K[0],
                             info->K[4],
                             info->K[2],
                             info->K[5],
                             static_cast<int>(info->width),
                             static_cast<int>(info->height)};
    std::vector<std::string> rejections;
    const auto detections = detect(bgr, depth_m, camera, config_, &rejections);
    for (const auto& r : rejections) count("rejected/" + r);

    adm::ObservationArray out;
    out.header.stamp = color->header.stamp;
    auto observation = [&](const std::string& cls, const Eigen::Vector3d& p, double confidence,
                           bool absent, const std::string& frame,
                           const Eigen::Quaterniond& orientation) {
      adm::Observation o;
      o.class_name = cls;
      o.pose.header.frame_id = frame;
      o.pose.header.stamp = color->header.stamp;
      o.pose.pose.position.x = p.x();
      o.pose.pose.position.y = p.y();
      o.pose.pose.position.z = p.z();
      o.pose.pose.orientation.w = orientation.w();
      o.pose.pose.orientation.x = orientation.x();
      o.pose.pose.orientation.y = orientation.y();
      o.pose.pose.orientation.z = orientation.z();
      o.confidence = static_cast<float>(confidence);
      o.source = "onboard";
      o.sensor_id = sensor_id_;
      o.absent = absent;
      return o;
    };
    std::vector<memory::Sighting> seen;
    std::vector<std::pair<const Detection*, Eigen::Quaterniond>> on_floor;  // in the base frame
    const Eigen::Quaterniond map_from_base(map_from_camera.linear() *
                                           base_from_camera.linear().transpose());
    for (const auto& d : detections) {
      const Eigen::Vector3d in_base = base_from_camera * d.position;
      if (!onFloor(in_base, config_.max_floor_height)) {
        count("rejected/off_floor");  // the can in the gripper, or on a shelf
        continue;
      }
      const ColourClass* cls = findClass(config_, d.class_name);
      // base_footprint's z is up from the floor: it judges whether the can lies.
      const auto lying = cls == nullptr
                             ? std::nullopt
                             : lyingAxisYaw(base_from_camera.linear() * d.axis, in_base.z(), *cls);
      if (lying) count("lying");
      const Eigen::Quaterniond in_base_orientation = containerOrientation(lying);
      on_floor.emplace_back(&d, in_base_orientation);
      const Eigen::Vector3d in_map = map_from_camera * d.position;
      seen.push_back({d.class_name, in_map});
      out.observations.push_back(observation(d.class_name, in_map, d.confidence, false, map_frame_,
                                             map_from_base * in_base_orientation));
    }
    // Verified absence (memory's rule), per candidate of every record: "seen whole" is where
    // a can would be clearly visible (its whole silhouette in view and in range) and the
    // camera sees through it.
    if (records) {
      const Eigen::Isometry3d camera_from_map = map_from_camera.inverse();
      const Eigen::Vector3d eye = map_from_camera.translation();
      for (const auto& r : records->records) {
        const auto status = messages::statusFromMessage(r.status);
        const ColourClass* cls = findClass(config_, r.class_name);
        // No colour to look for, or a status of another version: never judged absent.
        if (r.num_candidates == 0 || !status || cls == nullptr) continue;
        std::vector<Eigen::Vector3d> spots;  // where each candidate's centroid was seen
        for (const auto& c : r.candidates)
          spots.emplace_back(c.position.x, c.position.y, c.position.z);
        if (spots.empty())
          spots.emplace_back(r.pose.position.x, r.pose.position.y, r.pose.position.z);
        const auto seen_whole = [&](const Eigen::Vector3d& spot) {
          // The can stands with its centroid at the candidate's height (on the floor: half
          // its height; an aerial report says 0, the floor).
          const Eigen::Vector3d base(spot.x(), spot.y(), std::max(0.0, spot.z() - cls->height / 2));
          std::vector<Eigen::Vector3d> silhouette;
          for (const auto& p : silhouettePoints(base, eye, cls->diameter / 2, cls->height)) {
            silhouette.push_back(camera_from_map * p);
          }
          return clearlyEmpty(silhouette, depth_m, camera, config_.min_depth, config_.absence_range,
                              config_.see_through_margin);
        };
        for (const auto& spot : spots) {
          if (!memory::verifiedAbsent(*status, r.class_name, spot, seen, config_.absence,
                                      seen_whole)) {
            continue;
          }
          out.observations.push_back(observation(r.class_name, spot, config_.absence.confidence,
                                                 true, map_frame_, Eigen::Quaterniond::Identity()));
        }
      }
    }
    if (!out.observations.empty()) {
      // roscpp leaves header.seq to the node; memory_server counts drops from its gaps.
      out.header.seq = ++published_seq_;
      observations_pub_.publish(out);
      count("published");
    }
    if (!on_floor.empty()) {
      // Every detection of every class in the base frame: the approach picks its own class.
      adm::ObservationArray targets;
      targets.header.stamp = color->header.stamp;
      for (const auto& [d, orientation] : on_floor) {
        targets.observations.push_back(observation(d->class_name, base_from_camera * d->position,
                                                   d->confidence, false, base_frame_, orientation));
      }
      target_pub_.publish(targets);
    }
  }

  void publishDiagnostics(const ros::TimerEvent&) {
    diagnostic_msgs::DiagnosticStatus status;
    status.name = "onboard_detector";
    status.hardware_id = sensor_id_;
    std::lock_guard<std::mutex> lock(mutex_);
    status.level =
        info_ ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN;
    status.message = info_ ? "running" : "no camera_info yet";
    for (const auto& [key, value] : counters_) {
      diagnostic_msgs::KeyValue kv;
      kv.key = key;
      kv.value = std::to_string(value);
      status.values.push_back(kv);
    }
    diagnostic_msgs::DiagnosticArray array;
    array.header.stamp = ros::Time::now();
    array.status.push_back(status);
    diagnostics_pub_.publish(array);
  }

  ros::NodeHandle nh_;
  DetectorConfig config_;
  std::string map_frame_ = "map", base_frame_ = "base_link", sensor_id_ = "d435i";
  double tf_timeout_ = 0.1;
  double depth_scale_ = 0.001;  // 16UC1 depth in millimetres
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  message_filters::Subscriber<sensor_msgs::Image> color_sub_, depth_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  ros::Subscriber info_sub_, records_sub_;
  ros::Publisher observations_pub_, target_pub_, diagnostics_pub_;
  std::uint32_t published_seq_ = 0;
  ros::Timer timer_;
  std::mutex mutex_;
  sensor_msgs::CameraInfo::ConstPtr info_;
  adm::MemorySnapshot::ConstPtr records_;
  std::map<std::string, std::uint64_t> counters_;
};

}  // namespace adm::perception

int main(int argc, char** argv) {
  ros::init(argc, argv, "onboard_detector");
  try {
    adm::perception::OnboardDetector node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM_NAMED("perception", "onboard_detector: " << e.what());
    return 1;
  }
  return 0;
}
