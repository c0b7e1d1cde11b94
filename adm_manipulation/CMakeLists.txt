# adm_manipulation: the skill executor. A ROS-free core (step resolution, standoff and
# collision checks, approach control) and the skill_executor node with its backends.
set(MANIPULATION_CORE ${PROJECT_NAME}_manipulation_core)

add_library(${MANIPULATION_CORE} src/executor.cpp)
target_include_directories(${MANIPULATION_CORE} PUBLIC include)
target_link_libraries(${MANIPULATION_CORE} ${PROJECT_NAME}_planner_core)

add_executable(skill_executor src/ros/backends.cpp src/ros/skill_executor_node.cpp)
add_dependencies(skill_executor ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(skill_executor ${MANIPULATION_CORE} ${PROJECT_NAME}_messages ${catkin_LIBRARIES})

install(TARGETS ${MANIPULATION_CORE} skill_executor
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  expect_test_result(gtest-test_manipulation_core.xml)
  catkin_add_gtest(test_manipulation_core test/test_executor.cpp test/test_main.cpp)
  target_link_libraries(test_manipulation_core ${MANIPULATION_CORE})
  target_compile_definitions(test_manipulation_core PRIVATE
    ADM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()
