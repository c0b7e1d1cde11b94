# adm_planner: attention retrieval (Eq. 6-7), the query u_t, plan schema and validation,
# D(P) and Affects, the policy backend and the receding-horizon controller. ROS-free core.
set(PLANNER_CORE ${PROJECT_NAME}_planner_core)

add_library(${PLANNER_CORE}
  src/affects.cpp
  src/completion.cpp
  src/controller.cpp
  src/exploration.cpp
  src/give_up.cpp
  src/llm_health.cpp
  src/llm_transport.cpp
  src/memory_mirror.cpp
  src/plan_io.cpp
  src/planning_session.cpp
  src/policy.cpp
  src/query.cpp
  src/query_schema.cpp
  src/retrieval.cpp
  src/skills.cpp
  src/stale_visits.cpp
  src/validator.cpp
)
target_link_libraries(${PLANNER_CORE} ${PROJECT_NAME}_memory_core ${YAML_CPP_LIBRARIES}
  nlohmann_json::nlohmann_json CURL::libcurl)

install(TARGETS ${PLANNER_CORE}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/planner/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}/planner
)

if(CATKIN_ENABLE_TESTING)
  expect_test_result(gtest-test_planner_core.xml)
  catkin_add_gtest(test_planner_core
    test/test_affects.cpp
    test/test_completion.cpp
    test/test_controller.cpp
    test/test_exploration.cpp
    test/test_give_up.cpp
    test/test_llm_health.cpp
    test/test_llm_transport.cpp
    test/test_main.cpp
    test/test_memory_mirror.cpp
    test/test_plan_io.cpp
    test/test_planning_session.cpp
    test/test_policy.cpp
    test/test_query.cpp
    test/test_query_schema.cpp
    test/test_retrieval.cpp
    test/test_stale_visits.cpp
    test/test_validator.cpp
  )
  target_link_libraries(test_planner_core ${PLANNER_CORE})
  target_compile_definitions(test_planner_core PRIVATE
    ADM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config" ADM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The one conversion layer between adm's messages and the cores' types (records, statuses, plan
# steps), for the planner and skill_executor; memory_server uses its status half
# (adm/memory/ros/status.hpp), which needs memory's types alone.
set(MESSAGES ${PROJECT_NAME}_messages)
add_library(${MESSAGES} src/ros/messages.cpp)
add_dependencies(${MESSAGES} ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(${MESSAGES} ${PLANNER_CORE} ${catkin_LIBRARIES})
install(TARGETS ${MESSAGES}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  expect_test_result(gtest-test_messages.xml)
  catkin_add_gtest(test_messages test/test_messages.cpp)
  target_link_libraries(test_messages ${MESSAGES})
endif()

add_executable(planner src/ros/planner_node.cpp)
add_dependencies(planner ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS}
  ${PROJECT_NAME}_gencfg)
target_link_libraries(planner ${MESSAGES} ${catkin_LIBRARIES})
install(TARGETS planner RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(benchmark_FOUND)
  add_executable(${PROJECT_NAME}_planner_bench bench/planner_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_planner_bench ${PLANNER_CORE} benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_planner_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
