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
  diagnostic_msgs
  diagnostic_updater
  geometry_msgs
  message_generation
  roscpp
  rospy
  std_msgs
  std_srvs
  tf2
  tf2_geometry_msgs
  tf2_ros
  visualization_msgs
)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_message_files(DIRECTORY adm_msgs/msg FILES
  Candidate.msg
  EntityRecord.msg
  FieldChange.msg
  MemoryChange.msg
  MemorySnapshot.msg
  Observation.msg
  ObservationArray.msg
  Plan.msg
  PlanStep.msg
  SkillOutcome.msg
)
add_service_files(DIRECTORY adm_msgs/srv FILES
  GetSnapshot.srv
  LoadStaticMemory.srv
  MarkAssigned.srv
  RequestPlan.srv
)
add_action_files(DIRECTORY adm_msgs/action FILES
  ExecuteSkill.action
)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS adm_memory/include
  LIBRARIES adm_memory_core
  CATKIN_DEPENDS
    actionlib actionlib_msgs diagnostic_msgs diagnostic_updater geometry_msgs message_runtime
    roscpp rospy std_msgs std_srvs tf2 tf2_geometry_msgs tf2_ros visualization_msgs
  DEPENDS EIGEN3 YAML_CPP
)

# rosmsg and rossrv look for definitions in <package>/msg, <package>/srv and
# <package>/action; ours live under adm_msgs/, so publish copies in share/ of devel and
# install space.
foreach(kind msg srv action)
  file(GLOB definitions "${CMAKE_CURRENT_SOURCE_DIR}/adm_msgs/${kind}/*")
  file(COPY ${definitions} DESTINATION "${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/${kind}")
  install(DIRECTORY adm_msgs/${kind}/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/${kind})
endforeach()

add_subdirectory(adm_memory)

install(DIRECTORY config launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

catkin_install_python(PROGRAMS
  scripts/scripted_observations.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/memory_server_inputs.test)
  add_rostest(test/memory_server_restart.test)
endif()
