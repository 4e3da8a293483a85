cmake_minimum_required(VERSION 3.10)
project(rescue_slam)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib rescue_msgs rescue_common nav_msgs geometry_msgs sensor_msgs visualization_msgs tf2 tf2_ros tf2_geometry_msgs diagnostic_updater)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc video imgcodecs)
# SuiteSparse 5.12 ships neither a CMake config nor pkg-config: find CHOLMOD directly.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rescue_slam_core rescue_slam_vision rescue_slam_store rescue_slam_node_options
  CATKIN_DEPENDS rescue_msgs rescue_common nav_msgs geometry_msgs
  DEPENDS EIGEN3 CHOLMOD)

# ROS-free core: Eigen only. Nothing in src/ outside src/nodelets may include a ROS header.
add_library(rescue_slam_core
  src/dead_reckoning.cpp
  src/wheel_odometry.cpp
  src/heading_filter.cpp
  src/pose_graph.cpp
  src/step_detector.cpp
  src/pedestrian_dead_reckoning.cpp
  src/rfid_slam.cpp
  src/scan_matcher.cpp
  src/laser_loop_closure.cpp
  src/slip_classifier.cpp
  src/rfid_slam_graph.cpp
  src/drfid.cpp
  src/drfid_agent.cpp
  src/odometry_increments.cpp)
target_include_directories(rescue_slam_core PUBLIC include ${CHOLMOD_INCLUDE_DIR})
find_package(yaml-cpp REQUIRED)
# rescue_common_core only (ROS-free): SE(2) helpers, the team file, parameter sets.
target_link_libraries(rescue_slam_core PUBLIC Eigen3::Eigen ${CHOLMOD_LIBRARY} yaml-cpp rescue_common_core)

# The station's part of the mission store (SQLite), ROS-free, apart so that the rest of the core needs no SQLite.
find_package(SQLite3 REQUIRED)
add_library(rescue_slam_store src/station_store.cpp)
target_include_directories(rescue_slam_store PUBLIC include)
target_link_libraries(rescue_slam_store PUBLIC Eigen3::Eigen SQLite::SQLite3)

# Visual odometry (OpenCV KLT) in its own core library, so the rest of the core stays Eigen-only.
add_library(rescue_slam_vision src/visual_odometry.cpp)
target_include_directories(rescue_slam_vision PUBLIC include ${OpenCV_INCLUDE_DIRS})
target_link_libraries(rescue_slam_vision PUBLIC rescue_slam_core ${OpenCV_LIBS})

# The nodelets' options and their parameter sets (the visual odometry's options bring OpenCV's types along).
add_library(rescue_slam_node_options src/node_options.cpp)
target_link_libraries(rescue_slam_node_options PUBLIC rescue_slam_core rescue_slam_vision)

# Nodelets: thin glue between messages, parameters and the core.
add_library(rescue_slam_nodelets
  src/nodelets/dead_reckoning_nodelet.cpp
  src/nodelets/odometry_increments_nodelet.cpp
  src/nodelets/sensor_relay_nodelet.cpp
  src/nodelets/wheel_odometry_nodelet.cpp
  src/nodelets/pdr_nodelet.cpp
  src/nodelets/scan_matcher_nodelet.cpp
  src/nodelets/visual_odometry_nodelet.cpp
  src/nodelets/rfid_edge_estimator_nodelet.cpp
  src/nodelets/rfid_slam_station_nodelet.cpp
  src/nodelets/drfid_agent_nodelet.cpp)
target_include_directories(rescue_slam_nodelets PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(rescue_slam_nodelets rescue_slam_core rescue_slam_vision rescue_slam_store rescue_slam_node_options ${catkin_LIBRARIES})
add_dependencies(rescue_slam_nodelets ${catkin_EXPORTED_TARGETS})

# Optimises a g2o file (bench/posegraph_vs_gtsam runs it beside GTSAM).
add_executable(optimize_g2o src/tools/optimize_g2o.cpp)
target_link_libraries(optimize_g2o rescue_slam_core)
# Counts steps in an accelerometer CSV (bench/pdr_steps runs it on the Oxford step-counter data).
add_executable(count_steps src/tools/count_steps.cpp)
target_link_libraries(count_steps rescue_slam_core)

# Runs the scan matcher over a CARMEN laser log (bench/relations, bench/corrected_log, bench/pose_speed).
add_executable(match_laser_log src/tools/match_laser_log.cpp)
target_link_libraries(match_laser_log rescue_slam_core)

# Plain and slip-sensitive wheel odometry over a slip_dataset CSV (bench/slip_detection).
add_executable(slip_odometry_eval src/tools/slip_odometry_eval.cpp)
target_link_libraries(slip_odometry_eval rescue_slam_core)

# Trains and evaluates the visual odometry on vo_dataset sequences (bench/visual_odometry).
add_executable(visual_odometry_eval src/tools/visual_odometry_eval.cpp)
target_link_libraries(visual_odometry_eval rescue_slam_vision)

install(TARGETS rescue_slam_core rescue_slam_vision rescue_slam_store rescue_slam_node_options visual_odometry_eval rescue_slam_nodelets optimize_g2o count_steps match_laser_log slip_odometry_eval
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_dead_reckoning test/test_dead_reckoning.cpp)
  target_link_libraries(test_dead_reckoning rescue_slam_core)
  catkin_add_gtest(test_odometry_increments test/test_odometry_increments.cpp test/gtest_main.cpp)
  target_link_libraries(test_odometry_increments rescue_slam_core)
  catkin_add_gtest(test_pose_graph test/test_pose_graph.cpp)
  target_link_libraries(test_pose_graph rescue_slam_core)
  add_dependencies(test_pose_graph optimize_g2o)
  target_compile_definitions(test_pose_graph PRIVATE OPTIMIZE_G2O_TOOL="$<TARGET_FILE:optimize_g2o>")
  catkin_add_gtest(test_rfid_slam test/test_rfid_slam.cpp test/gtest_main.cpp)
  target_link_libraries(test_rfid_slam rescue_slam_core)
  catkin_add_gtest(test_scan_matcher test/test_scan_matcher.cpp test/gtest_main.cpp)
  target_link_libraries(test_scan_matcher rescue_slam_core)
  catkin_add_gtest(test_laser_loop_closure test/test_laser_loop_closure.cpp test/gtest_main.cpp)
  target_link_libraries(test_laser_loop_closure rescue_slam_core)
  catkin_add_gtest(test_slip_classifier test/test_slip_classifier.cpp test/gtest_main.cpp)
  target_link_libraries(test_slip_classifier rescue_slam_core)
  target_compile_definitions(test_slip_classifier PRIVATE RESCUE_SLAM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  catkin_add_gtest(test_visual_odometry test/test_visual_odometry.cpp test/gtest_main.cpp)
  target_link_libraries(test_visual_odometry rescue_slam_vision)
  catkin_add_gtest(test_station_store test/test_station_store.cpp test/gtest_main.cpp)
  target_link_libraries(test_station_store rescue_slam_store SQLite::SQLite3)
  catkin_add_gtest(test_rfid_slam_graph test/test_rfid_slam_graph.cpp test/gtest_main.cpp)
  target_link_libraries(test_rfid_slam_graph rescue_slam_core)
  catkin_add_gtest(test_drfid test/test_drfid.cpp test/test_drfid_agent.cpp test/gtest_main.cpp)
  target_link_libraries(test_drfid rescue_slam_core)
  catkin_add_gtest(test_slam_node_options test/test_node_options.cpp test/gtest_main.cpp)
  target_link_libraries(test_slam_node_options rescue_slam_node_options)
  target_compile_definitions(test_slam_node_options PRIVATE RESCUE_SLAM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  catkin_add_gtest(test_step_detector test/test_step_detector.cpp)
  target_link_libraries(test_step_detector rescue_slam_core)
  catkin_add_gtest(test_wheel_odometry test/test_wheel_odometry.cpp)
  target_link_libraries(test_wheel_odometry rescue_slam_core)
  catkin_add_gtest(test_heading_filter test/test_heading_filter.cpp test/gtest_main.cpp)
  target_link_libraries(test_heading_filter rescue_slam_core)
endif()
