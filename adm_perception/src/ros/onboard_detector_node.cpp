// onboard_detector: RealSense colour + aligned depth -> HSV segmentation -> depth
// back-projection -> PCL outlier removal and centroid -> tf2 to map at the image stamp ->
// observations with source onboard, verified absences of memory candidates in view, and the
// approach targets (every detection, with its class) in the base frame. Every depth frame goes
// into SeenSpace, the octree of what the camera has seen, on which absences are judged; its
// occupied voxels above the floor go to rviz (perception/seen_space).
#include <adm/EntityRecord.h>
#include <adm/MemorySnapshot.h>
#include <adm/ObservationArray.h>
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "adm/memory/ros/status.hpp"
#include "adm/memory/static_memory.hpp"
#include "adm/perception/detector.hpp"
#include "adm/perception/seen_space.hpp"

namespace adm::perception {
namespace {

SeenSpaceConfig loadSeenSpaceConfig(const ros::NodeHandle& pnh) {
  SeenSpaceConfig c;
  pnh.param("seen_space/resolution", c.resolution, c.resolution);
  pnh.param("seen_space/max_range", c.max_range, c.max_range);
  pnh.param("seen_space/prob_hit", c.prob_hit, c.prob_hit);
  pnh.param("seen_space/prob_miss", c.prob_miss, c.prob_miss);
  pnh.param("seen_space/clamp_min", c.clamp_min, c.clamp_min);
  pnh.param("seen_space/clamp_max", c.clamp_max, c.clamp_max);
  pnh.param("seen_space/rays_per_frame", c.rays_per_frame, c.rays_per_frame);
  pnh.param("seen_space/max_height", c.max_height, c.max_height);
  if (c.resolution <= 0.0 || c.max_range <= 0.0 || c.rays_per_frame < 0 || c.prob_hit <= 0.5 ||
      c.prob_miss >= 0.5 || c.clamp_min >= c.clamp_max) {
    throw std::runtime_error(
        "seen_space: resolution and max_range > 0, rays_per_frame >= 0, prob_hit > 0.5 > "
        "prob_miss and clamp_min < clamp_max are required");
  }
  return c;
}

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

/// What the seen-space thread needs of a frame: its depth and camera pose, what the frame
/// sighted (the absence rule's second part) and memory's records when it came.
struct SpaceFrame {
  cv::Mat depth_m;
  CameraModel camera;
  Eigen::Isometry3d map_from_camera = Eigen::Isometry3d::Identity();
  ros::Time stamp;
  std::vector<Footprint> robot;  ///< returns within them are the robot itself
  std::vector<memory::Sighting> seen;
  adm::MemorySnapshot::ConstPtr records;
};

class OnboardDetector {
 public:
  using Policy =
      message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::Image>;

  OnboardDetector(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), seen_space_(loadSeenSpaceConfig(pnh)), tf_listener_(tf_buffer_) {
    std::string classes;
    if (!pnh.getParam("classes", classes))
      throw std::runtime_error("parameter `classes` is missing");
    config_ = loadDetectorConfig(classes);
    // The stations: what the camera sees inside one was delivered there (memory refuses it as
    // inside_station), so it tells nothing of a record's spot beside the bin.
    std::string static_path;
    if (pnh.getParam("static_memory", static_path)) {
      statics_ = memory::loadStaticMemory(static_path);
    } else {
      ROS_WARN(
          "onboard_detector: no ~static_memory: a can seen in a bin holds off the absence "
          "of a record beside it");
    }
    if (!nh_.getParam("memory_server/station_radius", station_radius_)) {
      ROS_WARN_STREAM(
          "onboard_detector: no memory_server/station_radius: a point station's "
          "footprint is taken as "
          << station_radius_ << " m");
    }
    pnh.param("map_frame", map_frame_, map_frame_);
    pnh.param("base_frame", base_frame_, base_frame_);
    pnh.param("tf_timeout", tf_timeout_, tf_timeout_);
    pnh.param("depth_scale", depth_scale_, depth_scale_);
    pnh.param("sensor_id", sensor_id_, sensor_id_);
    pnh.param("absence_range", config_.absence_range, config_.absence_range);
    pnh.param("max_floor_height", config_.max_floor_height, config_.max_floor_height);
    pnh.param("footprint_radius", footprint_radius_, footprint_radius_);
    pnh.param("gripper_frame", gripper_frame_, gripper_frame_);
    pnh.param("gripper_radius", gripper_radius_, gripper_radius_);
    pnh.param("low_obstacles/cell", low_obstacle_cell_, low_obstacle_cell_);
    pnh.param("low_obstacles/max_height", low_obstacle_height_, low_obstacle_height_);
    pnh.param("floor_seen/band", floor_band_, floor_band_);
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
    map_sub_ = nh_.subscribe("map", 1, &OnboardDetector::onMap, this);
    observations_pub_ = nh_.advertise<adm::ObservationArray>("observations/onboard", 10);
    target_pub_ = nh_.advertise<adm::ObservationArray>("perception/targets", 10);
    diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 1);
    markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("perception/seen_space", 1);
    low_obstacles_pub_ =
        nh_.advertise<nav_msgs::OccupancyGrid>("perception/low_obstacles", 1, /*latch=*/true);
    floor_seen_pub_ =
        nh_.advertise<nav_msgs::OccupancyGrid>("perception/floor_seen", 1, /*latch=*/true);
    timer_ = nh_.createTimer(ros::Duration(1.0), &OnboardDetector::publishDiagnostics, this);
    space_thread_ = std::thread(&OnboardDetector::seenSpaceLoop, this);
  }
  ~OnboardDetector() {
    {
      std::lock_guard<std::mutex> lock(space_mutex_);
      stopping_ = true;
    }
    space_ready_.notify_one();
    space_thread_.join();
  }
  OnboardDetector(const OnboardDetector&) = delete;
  OnboardDetector& operator=(const OnboardDetector&) = delete;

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
  /// The LiDAR's map: its geometry is the low-obstacle grid's, so that move_base's costmap
  /// can stack the two.
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    if (!(msg->info.resolution > 0.0F) || msg->info.width == 0 || msg->info.height == 0) {
      count("rejected/bad_map");
      return;
    }
    FloorGrid geometry;
    geometry.origin = Eigen::Vector2d(msg->info.origin.position.x, msg->info.origin.position.y);
    geometry.cell = msg->info.resolution;
    geometry.width = static_cast<int>(msg->info.width);
    geometry.height = static_cast<int>(msg->info.height);
    std::lock_guard<std::mutex> lock(mutex_);
    map_geometry_ = geometry;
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
    const Eigen::Isometry3d map_from_base = map_from_camera * base_from_camera.inverse();
    SpaceFrame frame{depth_m.clone(),
                     camera,
                     map_from_camera,
                     color->header.stamp,
                     robotAt(map_from_base, color->header.stamp),
                     {},
                     records};
    std::vector<std::pair<const Detection*, Eigen::Quaterniond>> on_floor;  // in the base frame
    const Eigen::Quaterniond base_in_map(map_from_base.linear());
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
      if (statics_.insideStation(in_map, station_radius_)) {
        count("sighted_in_station");  // still reported: memory counts it as inside_station
      } else {
        frame.seen.push_back({d.class_name, in_map});
      }
      out.observations.push_back(observation(d.class_name, in_map, d.confidence, false, map_frame_,
                                             base_in_map * in_base_orientation,
                                             color->header.stamp));
    }
    publishObservations(out);
    if (!on_floor.empty()) {
      // Every detection of every class in the base frame: the approach picks its own class.
      adm::ObservationArray targets;
      targets.header.stamp = color->header.stamp;
      for (const auto& [d, orientation] : on_floor) {
        targets.observations.push_back(observation(d->class_name, base_from_camera * d->position,
                                                   d->confidence, false, base_frame_, orientation,
                                                   color->header.stamp));
      }
      target_pub_.publish(targets);
    }
    // The octree's insertion takes longer than the detection (tens of ms a frame): it runs on
    // its own thread, on the newest frame, so that it never holds back the next frames.
    {
      std::lock_guard<std::mutex> lock(space_mutex_);
      if (space_frame_) count("seen_space_superseded");  // a newer frame came before it was taken
      space_frame_ = std::move(frame);
    }
    space_ready_.notify_one();
  }

  /// The robot's base and, when TF has it at `stamp`, its gripper with what it holds: the
  /// depth camera's returns there are the robot, not the world.
  std::vector<Footprint> robotAt(const Eigen::Isometry3d& map_from_base, const ros::Time& stamp) {
    std::vector<Footprint> robot{{map_from_base.translation().head<2>(), footprint_radius_}};
    if (gripper_frame_.empty()) return robot;
    try {
      const auto gripper =
          tf_buffer_.lookupTransform(map_frame_, gripper_frame_, stamp, ros::Duration(tf_timeout_));
      robot.push_back(
          {{gripper.transform.translation.x, gripper.transform.translation.y}, gripper_radius_});
    } catch (const tf2::TransformException& e) {
      count("no_gripper_pose");  // its returns may go in as the world's: a held can among them
      ROS_WARN_STREAM_THROTTLE_NAMED(10.0, "perception",
                                     "no gripper pose at the image stamp: " << e.what());
    }
    return robot;
  }

  adm::Observation observation(const std::string& cls, const Eigen::Vector3d& p, double confidence,
                               bool absent, const std::string& frame,
                               const Eigen::Quaterniond& orientation,
                               const ros::Time& stamp) const {
    adm::Observation o;
    o.class_name = cls;
    o.pose.header.frame_id = frame;
    o.pose.header.stamp = stamp;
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
  }

  void publishObservations(adm::ObservationArray& out) {
    if (out.observations.empty()) return;
    // roscpp leaves header.seq to the node; memory_server counts drops from its gaps. Two
    // threads publish: the seq and the publication go together.
    std::lock_guard<std::mutex> lock(publish_mutex_);
    out.header.seq = ++published_seq_;
    observations_pub_.publish(out);
    count("published");
  }

  /// The seen-space thread: each frame into the octree, then the verified absences it allows.
  void seenSpaceLoop() {
    while (true) {
      SpaceFrame frame;
      {
        std::unique_lock<std::mutex> lock(space_mutex_);
        space_ready_.wait(lock, [this] { return stopping_ || space_frame_.has_value(); });
        if (stopping_) return;
        frame = std::move(*space_frame_);
        space_frame_.reset();
      }
      const double stamp = frame.stamp.toSec();
      if (stamp < newest_frame_ - 1.0) {  // the clock went back (a bag played again)
        seen_space_.clear();
        newest_frame_ = stamp;
        count("seen_space_reset");
      }
      newest_frame_ = std::max(newest_frame_, stamp);
      seen_space_.insertDepth(frame.depth_m, frame.camera, frame.map_from_camera, stamp,
                              frame.robot);
      count("seen_space_frames");
      seen_space_bytes_ = seen_space_.tree().memoryUsage();
      adm::ObservationArray absences;
      absences.header.stamp = frame.stamp;
      if (frame.records) judgeAbsences(frame, absences);
      publishObservations(absences);
      // What the octree holds, for navigation and rviz, once a second of wall time: the
      // grid and the markers go over every leaf.
      const auto now = std::chrono::steady_clock::now();
      if (now - last_space_output_ >= std::chrono::seconds(1)) {
        last_space_output_ = now;
        publishFloorGrids();
        publishSeenSpace();
      }
    }
  }

  /// Verified absence (memory's rule), per candidate of every record in view: "seen whole" is
  /// that the volume a can would fill there was observed free, every voxel of it, since the
  /// record's latest evidence (SeenSpace, over every frame so far, this one included).
  void judgeAbsences(const SpaceFrame& frame, adm::ObservationArray& out) const {
    const Eigen::Isometry3d camera_from_map = frame.map_from_camera.inverse();
    for (const auto& r : frame.records->records) {
      const auto status = messages::statusFromMessage(r.status);
      const ColourClass* cls = findClass(config_, r.class_name);
      // No colour to look for, or a status of another version: never judged absent.
      if (r.num_candidates == 0 || !status || cls == nullptr) continue;
      std::vector<Eigen::Vector3d> spots;  // where each candidate's centroid was seen
      for (const auto& c : r.candidates)
        spots.emplace_back(c.position.x, c.position.y, c.position.z);
      if (spots.empty())
        spots.emplace_back(r.pose.position.x, r.pose.position.y, r.pose.position.z);
      const double since = r.stamp.toSec();
      const auto seen_whole = [&](const Eigen::Vector3d& spot) {
        // Judged in view only, once a frame: an absence report is this frame's evidence.
        return inFrustum(camera_from_map * spot, frame.camera, config_.min_depth,
                         config_.absence_range) &&
               containerVolume(seen_space_, spot, cls->diameter / 2, cls->height, since)
                   .seenEmpty();
      };
      for (const auto& spot : spots) {
        if (memory::verifiedAbsent(*status, r.class_name, spot, frame.seen, config_.absence,
                                   seen_whole)) {
          out.observations.push_back(observation(r.class_name, spot, config_.absence.confidence,
                                                 true, map_frame_, Eigen::Quaterniond::Identity(),
                                                 frame.stamp));
        }
      }
    }
  }

  void publishDiagnostics(const ros::TimerEvent&) {
    diagnostic_msgs::KeyValue tree;
    tree.key = "seen_space_bytes";  // OctoMap's estimate of the octree's memory
    tree.value = std::to_string(seen_space_bytes_.load());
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
    status.values.push_back(tree);
    diagnostic_msgs::DiagnosticArray array;
    array.header.stamp = ros::Time::now();
    array.status.push_back(status);
    diagnostics_pub_.publish(array);
  }

  /// (Seen-space thread.) The occupied voxels above the floor's, as octomap_server shows its
  /// occupied cells: one CUBE_LIST of voxel-sized cubes, coloured by height.
  void publishSeenSpace() {
    if (markers_pub_.getNumSubscribers() == 0) return;
    visualization_msgs::Marker cubes;
    cubes.header.frame_id = map_frame_;
    cubes.header.stamp = ros::Time::now();
    cubes.ns = "seen_space_occupied";
    cubes.type = visualization_msgs::Marker::CUBE_LIST;
    cubes.pose.orientation.w = 1.0;
    constexpr double kShownHeight = 0.5;  // m: the twin's arena and the robot's reach
    cubes.scale.x = cubes.scale.y = cubes.scale.z = seen_space_.resolution();
    for (const auto& c :
         seen_space_.occupiedCentres(1.5 * seen_space_.resolution(), kShownHeight)) {
      geometry_msgs::Point p;
      p.x = c.x();
      p.y = c.y();
      p.z = c.z();
      cubes.points.push_back(p);
      std_msgs::ColorRGBA colour;
      const double share = std::clamp(c.z() / kShownHeight, 0.0, 1.0);
      colour.r = static_cast<float>(1.0 - share);
      colour.g = static_cast<float>(0.4 + 0.4 * share);
      colour.b = static_cast<float>(share);
      colour.a = 0.8F;
      cubes.colors.push_back(colour);
    }
    cubes.action =
        cubes.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
    visualization_msgs::MarkerArray array;
    array.markers.push_back(cubes);
    markers_pub_.publish(array);
  }

  /// (Seen-space thread.) What lies on the floor below the LiDAR's plane, for navigation and
  /// the validator, and where the camera has seen the floor, for exploration: on /map's
  /// cells once it came, else on the box of what the camera has seen.
  void publishFloorGrids() {
    std::optional<FloorGrid> map_geometry;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      map_geometry = map_geometry_;
    }
    const FloorGrid geometry =
        map_geometry ? *map_geometry : seenBox(seen_space_, low_obstacle_cell_);
    if (geometry.width <= 0 || geometry.height <= 0) return;
    low_obstacles_pub_.publish(gridMessage(
        lowObstacles(seen_space_, geometry, 1.5 * seen_space_.resolution(), low_obstacle_height_)));
    floor_seen_pub_.publish(gridMessage(floorSeen(seen_space_, geometry, floor_band_)));
  }

  nav_msgs::OccupancyGrid gridMessage(FloorGrid grid) const {
    nav_msgs::OccupancyGrid msg;
    msg.header.frame_id = map_frame_;
    msg.header.stamp = ros::Time::now();
    msg.info.map_load_time = msg.header.stamp;
    msg.info.resolution = static_cast<float>(grid.cell);
    msg.info.width = static_cast<std::uint32_t>(grid.width);
    msg.info.height = static_cast<std::uint32_t>(grid.height);
    msg.info.origin.position.x = grid.origin.x();
    msg.info.origin.position.y = grid.origin.y();
    msg.info.origin.orientation.w = 1.0;
    msg.data = std::move(grid.data);
    return msg;
  }

  ros::NodeHandle nh_;
  DetectorConfig config_;
  memory::StaticMemory statics_;
  double station_radius_ = 0.15;  // memory_server's: a point station's footprint
  // The seen-space thread's own: nothing else touches them.
  SeenSpace seen_space_;
  double newest_frame_ = 0.0;  ///< s: the newest frame's stamp in seen_space_
  std::chrono::steady_clock::time_point last_space_output_;
  std::atomic<std::size_t> seen_space_bytes_{0};  ///< for the diagnostics
  /// m: the robot's base (config/jetrover/executor.yaml's footprint_radius): returns within
  /// it are the robot, not the world.
  double footprint_radius_ = 0.22;
  /// The gripper's TF frame (empty: none) and the disc about it that it and a held can fill.
  std::string gripper_frame_;
  double gripper_radius_ = 0.1;
  double low_obstacle_cell_ = 0.05;        ///< m, the cells without a LiDAR map to take them from
  std::optional<FloorGrid> map_geometry_;  ///< the LiDAR map's, guarded by mutex_
  /// m: what lies lower the LiDAR cannot see. The stock JetRover's LiDAR: base_footprint ->
  /// base_link 0.11609 + base_link -> lidar_link 0.04052 (../shared/JETROVER.md).
  double low_obstacle_height_ = 0.157;
  /// m: a voxel this low that was observed shows the floor under it (floorSeen); a lying
  /// can is 0.066 m high.
  double floor_band_ = 0.05;
  std::mutex space_mutex_;  ///< guards space_frame_ and stopping_
  std::condition_variable space_ready_;
  std::optional<SpaceFrame> space_frame_;  ///< the newest frame not yet in seen_space_
  bool stopping_ = false;
  std::thread space_thread_;
  std::mutex publish_mutex_;
  std::string map_frame_ = "map", base_frame_ = "base_link", sensor_id_ = "d435i";
  double tf_timeout_ = 0.1;
  double depth_scale_ = 0.001;  // 16UC1 depth in millimetres
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  message_filters::Subscriber<sensor_msgs::Image> color_sub_, depth_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  ros::Subscriber info_sub_, records_sub_, map_sub_;
  ros::Publisher observations_pub_, target_pub_, diagnostics_pub_, markers_pub_, low_obstacles_pub_,
      floor_seen_pub_;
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
