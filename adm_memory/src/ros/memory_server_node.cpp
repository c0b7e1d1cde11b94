#include <ros/ros.h>

#include "memory_server.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "memory_server");
  try {
    adm::memory::MemoryServer server(ros::NodeHandle(), ros::NodeHandle("~"));
    // Two threads: a callback waiting on TF must not hold up services and timers.
    ros::MultiThreadedSpinner spinner(2);
    spinner.spin();
  } catch (const adm::memory::MemoryError& e) {
    ROS_FATAL_STREAM_NAMED("memory", e.what());
    return 1;
  }
  return 0;
}
