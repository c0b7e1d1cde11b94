cmake_minimum_required(VERSION 3.0.2)
project(adm)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-Wall -Wextra -Wpedantic)

find_package(catkin REQUIRED COMPONENTS
  actionlib
  actionlib_msgs
  cv_bridge
  diagnostic_msgs
  diagnostic_updater
  dynamic_reconfigure
  geometry_msgs
  message_filters
  message_generation
  move_base_msgs
  nav_msgs
  roscpp
  rospy
  sensor_msgs
  std_msgs
  std_srvs
  tf2
  tf2_geometry_msgs
  tf2_ros
  trajectory_msgs
  visualization_msgs
)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Google Benchmark (libbenchmark-dev): benchmarks print figures, tests never time anything.
find_package(benchmark QUIET)
find_package(Threads REQUIRED)
find_package(CURL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PCL REQUIRED COMPONENTS common filters)
# OctoMap, the system library (rosdep key liboctomap-dev), through its pkg-config file: a
# find_package(octomap) reads to catkin_lint as the ROS package of that name.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OCTOMAP REQUIRED octomap)

catkin_python_setup()

# The contracts of the whole graph live in adm_msgs/; their namespace is adm/.
set(ADM_MSGS_DIR ${PROJECT_NAME}_msgs)
add_message_files(DIRECTORY ${ADM_MSGS_DIR}/msg FILES
  AerialSweep.msg
  Candidate.msg
  EntityRecord.msg
  FieldChange.msg
  MemoryChange.msg
  MemorySnapshot.msg
  Observation.msg
  ObservationArray.msg
  Plan.msg
  PlanStep.msg
  PlannerStatus.msg
  SkillOutcome.msg
)
add_service_files(DIRECTORY ${ADM_MSGS_DIR}/srv FILES
  ApplyOutcome.srv
  GetSnapshot.srv
  LoadStaticMemory.srv
  MarkAssigned.srv
  RequestPlan.srv
)
add_action_files(DIRECTORY ${ADM_MSGS_DIR}/action FILES
  ExecuteSkill.action
)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs std_msgs)
generate_dynamic_reconfigure_options(cfg/Planner.cfg)

catkin_package(
  INCLUDE_DIRS ${PROJECT_NAME}_memory/include ${PROJECT_NAME}_planner/include
  LIBRARIES ${PROJECT_NAME}_memory_core ${PROJECT_NAME}_planner_core
  CATKIN_DEPENDS
    actionlib actionlib_msgs cv_bridge diagnostic_msgs diagnostic_updater dynamic_reconfigure
    geometry_msgs message_filters message_runtime move_base_msgs nav_msgs roscpp rospy sensor_msgs std_msgs
    std_srvs tf2 tf2_geometry_msgs tf2_ros trajectory_msgs visualization_msgs
  DEPENDS EIGEN3 YAML_CPP
)

include_directories(
  ${PROJECT_NAME}_memory/include
  ${PROJECT_NAME}_planner/include
  ${catkin_INCLUDE_DIRS}
)
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS}
  ${OCTOMAP_INCLUDE_DIRS})

# rosmsg and rossrv look for definitions in <package>/msg, /srv and /action; ours live under
# adm_msgs/, so publish copies in share/ of devel and install space.
foreach(kind msg srv action)
  file(GLOB definitions "${CMAKE_CURRENT_SOURCE_DIR}/${ADM_MSGS_DIR}/${kind}/*")
  file(COPY ${definitions}
    DESTINATION "${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/${kind}")
  install(DIRECTORY ${ADM_MSGS_DIR}/${kind}/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/${kind})
endforeach()

# Every test suite names the result file it must write, so that scripts/test_summary.py counts
# a suite that failed to build or never reported as failed (see build/adm_expected_results.txt).
function(expect_test_result file_name)
  set_property(GLOBAL APPEND PROPERTY ADM_EXPECTED_RESULTS ${file_name})
endfunction()

add_subdirectory(${PROJECT_NAME}_memory)
add_subdirectory(${PROJECT_NAME}_planner)
add_subdirectory(${PROJECT_NAME}_manipulation)
add_subdirectory(${PROJECT_NAME}_perception)
add_subdirectory(sim)

catkin_install_python(PROGRAMS
  ${PROJECT_NAME}_drone_bridge/scripts/tello_bridge
  ${PROJECT_NAME}_manipulation/scripts/hiwonder_arm_bridge
  ${PROJECT_NAME}_planner/scripts/fake_llm_server
  ${PROJECT_NAME}_planner/scripts/llm_client
  scripts/make_perception_bags.py
  scripts/mission_report.py
  scripts/scripted_observations.py
  scripts/twin_study.py
  scripts/twin_sweeps.py
  scripts/twin_worlds.py
  sim/scripts/bullet_world
  sim/scripts/sim_world
  sim/scripts/twin_move_base
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY config launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
install(DIRECTORY sim/urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/sim
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  foreach(launch_file bench_memory_flood bench_memory_latency hiwonder memory memory_demo planner
      replay sim stack twin)
    roslaunch_add_file_check(launch/${launch_file}.launch)
    expect_test_result(roslaunch-check_launch_${launch_file}.launch.xml)
  endforeach()
  # jetrover.launch runs hector_mapping, move_base and TEB, which Debian does not ship:
  # check it only where they are installed.
  find_package(hector_mapping QUIET)
  find_package(teb_local_planner QUIET)
  find_package(move_base QUIET)
  if(hector_mapping_FOUND AND teb_local_planner_FOUND AND move_base_FOUND)
    roslaunch_add_file_check(launch/jetrover.launch)
    expect_test_result(roslaunch-check_launch_jetrover.launch.xml)
  else()
    message(STATUS "hector_mapping, move_base or teb_local_planner missing: jetrover.launch not checked")
  endif()
  foreach(rostest_name
      jetrover_backend memory_server_inputs memory_server_restart onboard_detector
      planner_fallback planner_llm planner_policy replay sim_mission_llm tello_bridge
      sim_mission_policy sim_mission_restart sim_mission_memory_down sim_mission_executor_restart
      sim_mission_tf_gap sim_mission_llm_down sim_mission_reset memory_server_hostile
      llm_client_key planner_deadline sim_mission_local_llm sim_mission_pilot
      tello_driver_compat tello_bridge_gripper tello_bridge_link twin_mission_rendered twin_mission_faults
      planner_preempt_race hiwonder_arm_bridge sim_mission_smollm2 twin_mission_stock
      sim_mission_added_skill twin_low_obstacle twin_hidden_can)
    add_rostest(test/${rostest_name}.test)
    expect_test_result(rostest-test_${rostest_name}.xml)
  endforeach()
  get_property(expected_results GLOBAL PROPERTY ADM_EXPECTED_RESULTS)
  string(REPLACE ";" "\n" expected_results "${expected_results}")
  file(WRITE "${CMAKE_BINARY_DIR}/${PROJECT_NAME}_expected_results.txt" "${expected_results}\n")
endif()
