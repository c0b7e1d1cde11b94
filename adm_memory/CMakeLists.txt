# adm_memory: the dynamic memory M^d. A ROS-free core library (C++17, Eigen, yaml-cpp,
# nlohmann-json) plus the memory_server node and its benchmarks.
set(CORE ${PROJECT_NAME}_memory_core)

add_library(${CORE}
  src/absence.cpp
  src/belief.cpp
  src/config.cpp
  src/dynamic_memory.cpp
  src/journal.cpp
  src/memory_state.cpp
  src/mission_journal.cpp
  src/rules.cpp
  src/spatial_index.cpp
  src/static_memory.cpp
  src/types.cpp
)
target_link_libraries(${CORE} PRIVATE ${YAML_CPP_LIBRARIES} nlohmann_json::nlohmann_json)

add_executable(memory_server
  src/ros/conversions.cpp
  src/ros/marker_builder.cpp
  src/ros/memory_server.cpp
  src/ros/memory_server_node.cpp
)
add_dependencies(memory_server ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(memory_server ${CORE} ${catkin_LIBRARIES})

add_executable(${PROJECT_NAME}_journal_restart_bench bench/journal_restart_bench.cpp)
target_link_libraries(${PROJECT_NAME}_journal_restart_bench ${CORE})

add_executable(memory_flood_bench bench/memory_flood_bench.cpp)
add_dependencies(memory_flood_bench ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(memory_flood_bench ${catkin_LIBRARIES})

add_executable(memory_latency_bench bench/memory_latency_bench.cpp)
add_dependencies(memory_latency_bench ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(memory_latency_bench ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_journal_restart_bench ${CORE} memory_flood_bench memory_latency_bench
  memory_server
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/memory/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}/memory
)

if(benchmark_FOUND)
  add_executable(${PROJECT_NAME}_memory_bench bench/memory_update_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_memory_bench ${CORE} benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_memory_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(STATUS "libbenchmark-dev not found: the memory benchmark is not built")
endif()

if(CATKIN_ENABLE_TESTING)
  expect_test_result(gtest-test_memory_core.xml)
  catkin_add_gtest(test_memory_core
    test/test_absence.cpp
    test/test_belief.cpp
    test/test_dynamic_memory.cpp
    test/test_journal.cpp
    test/test_main.cpp
    test/test_rules.cpp
    test/test_static_memory.cpp
  )
  target_link_libraries(test_memory_core ${CORE} ${YAML_CPP_LIBRARIES})
  target_compile_definitions(test_memory_core PRIVATE
    ADM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config" ADM_TEST_DIR="${PROJECT_SOURCE_DIR}/test")
endif()
