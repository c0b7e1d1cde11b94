#include <csignal>
#include <iostream>

#include <ros/ros.h>

#include "memory_server.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "memory_server");
  // A file size limit (a full disk in tests, a quota on the robot) must fail the write, which
  // the journal reports, instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  // The handles outlive the server, so a refusal at start still reaches rosout.
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    adm::memory::MemoryServer server(nh, pnh);
    // Two threads: a callback waiting on TF must not hold up services and timers.
    ros::MultiThreadedSpinner spinner(2);
    spinner.spin();
  } catch (const std::exception& e) {
    std::cerr << "memory_server: refusing to start: " << e.what() << std::endl;
    ROS_FATAL_STREAM_NAMED("memory", "refusing to start: " << e.what());
    return 1;
  }
  return 0;
}
