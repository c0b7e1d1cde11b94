# adm_perception: onboard_detector. A ROS-free core (OpenCV segmentation, PCL centroid,
# frustum and occlusion geometry; the verified absence is memory's rule; SeenSpace, the
# stamped OctoMap of what the depth camera saw) and the node.
set(PERCEPTION_CORE ${PROJECT_NAME}_perception_core)

add_library(${PERCEPTION_CORE} src/detector.cpp src/seen_space.cpp)
target_include_directories(${PERCEPTION_CORE} PUBLIC include)
target_link_libraries(${PERCEPTION_CORE} ${PROJECT_NAME}_memory_core ${OpenCV_LIBRARIES} ${PCL_LIBRARIES}
  ${OCTOMAP_LINK_LIBRARIES} ${YAML_CPP_LIBRARIES})

add_executable(onboard_detector src/ros/onboard_detector_node.cpp)
add_dependencies(onboard_detector ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(onboard_detector ${PERCEPTION_CORE} ${catkin_LIBRARIES})

# The core on one saved frame, for the twin's scene tests (test/twin) and by hand.
add_executable(detect_frame src/tools/detect_frame.cpp)
target_link_libraries(detect_frame ${PERCEPTION_CORE} ${OpenCV_LIBRARIES} nlohmann_json::nlohmann_json)

install(TARGETS ${PERCEPTION_CORE} detect_frame onboard_detector
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  expect_test_result(gtest-test_perception_core.xml)
  catkin_add_gtest(test_perception_core test/test_detector.cpp test/test_seen_space.cpp
    test/test_main.cpp)
  target_link_libraries(test_perception_core ${PERCEPTION_CORE})
  target_compile_definitions(test_perception_core PRIVATE ADM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    ADM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(benchmark_FOUND)
  add_executable(${PROJECT_NAME}_perception_bench bench/detector_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_perception_bench ${PERCEPTION_CORE} benchmark::benchmark)
  target_compile_definitions(${PROJECT_NAME}_perception_bench PRIVATE ADM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  install(TARGETS ${PROJECT_NAME}_perception_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
