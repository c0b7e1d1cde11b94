# adm_memory: the dynamic memory M^d. A ROS-free core library plus the memory_server node.

add_library(adm_memory_core
  src/belief.cpp
  src/config.cpp
  src/dynamic_memory.cpp
  src/journal.cpp
  src/rules.cpp
  src/spatial_index.cpp
  src/static_memory.cpp
  src/types.cpp
)
target_include_directories(adm_memory_core PUBLIC include)
target_include_directories(adm_memory_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(adm_memory_core PRIVATE ${YAML_CPP_LIBRARIES} nlohmann_json::nlohmann_json)

install(TARGETS adm_memory_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(DIRECTORY include/adm_memory/
  DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/adm_memory
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_memory_core
    test/test_belief.cpp
    test/test_rules.cpp
    test/test_dynamic_memory.cpp
    test/test_journal.cpp
    test/test_static_memory.cpp
    test/test_main.cpp
  )
  target_link_libraries(test_memory_core adm_memory_core)
  target_compile_definitions(test_memory_core PRIVATE
    ADM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()

add_executable(memory_server
  src/ros/conversions.cpp
  src/ros/marker_builder.cpp
  src/ros/memory_server.cpp
  src/ros/memory_server_node.cpp
)
add_dependencies(memory_server ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_include_directories(memory_server SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(memory_server adm_memory_core ${catkin_LIBRARIES})
install(TARGETS memory_server
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

# Google Benchmark (libbenchmark-dev): figures are printed, never asserted.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(adm_memory_bench bench/memory_update_bench.cpp)
  target_link_libraries(adm_memory_bench adm_memory_core benchmark::benchmark)
else()
  message(STATUS "libbenchmark-dev not found: adm_memory_bench is not built")
endif()

add_executable(memory_latency_bench bench/memory_latency_bench.cpp)
add_dependencies(memory_latency_bench ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_include_directories(memory_latency_bench SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(memory_latency_bench ${catkin_LIBRARIES})
install(TARGETS memory_latency_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
