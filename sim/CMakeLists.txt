# sim: the task-level semantic grid simulator of the paper's benchmark and its CLI.
set(SIM_CORE ${PROJECT_NAME}_sim_core)

add_library(${SIM_CORE}
  src/episode.cpp
  src/llm_chooser.cpp
  src/readings.cpp
  src/scenario.cpp
  src/stats.cpp
  src/tape.cpp
)
target_include_directories(${SIM_CORE} PUBLIC include)
target_link_libraries(${SIM_CORE} ${PROJECT_NAME}_planner_core ${YAML_CPP_LIBRARIES})

add_executable(${PROJECT_NAME}_bench src/adm_bench.cpp)
target_link_libraries(${PROJECT_NAME}_bench ${SIM_CORE} Threads::Threads)
target_compile_definitions(${PROJECT_NAME}_bench PRIVATE
  ADM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  ADM_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_bench.py")

install(TARGETS ${PROJECT_NAME}_bench ${SIM_CORE}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  expect_test_result(gtest-test_sim.xml)
  catkin_add_gtest(test_sim test/test_main.cpp test/test_sim.cpp)
  target_link_libraries(test_sim ${SIM_CORE})
  target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/${PROJECT_NAME}_planner/test)
  target_compile_definitions(test_sim PRIVATE ADM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    ADM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
