cmake_minimum_required(VERSION 3.10)
project(rescue_explore)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib rescue_msgs rescue_common nav_msgs geometry_msgs
  visualization_msgs tf2 tf2_ros tf2_geometry_msgs diagnostic_updater actionlib)
find_package(Eigen3 REQUIRED)
find_package(Boost REQUIRED)  # Boost.CRC (header only) for the tag sections' CRC

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rescue_explore_core rescue_explore_node_options
  CATKIN_DEPENDS rescue_msgs rescue_common
  DEPENDS EIGEN3)

# ROS-free core: the standard library, Eigen, Boost.CRC. Nothing in src/ outside src/nodelets includes a ROS header.
add_library(rescue_explore_core
  src/graph.cpp
  src/multi_robot_planning.cpp
  src/local_navigation.cpp
  src/pose_memory.cpp
  src/deployment.cpp
  src/topological_map.cpp
  src/path_follower.cpp
  src/local_explorer.cpp
  src/monitoring_agent.cpp)
target_include_directories(rescue_explore_core PUBLIC include ${Boost_INCLUDE_DIRS})
target_link_libraries(rescue_explore_core PUBLIC Eigen3::Eigen)
target_compile_options(rescue_explore_core PRIVATE -fPIC)

# The nodelets' options and their parameter sets (rescue_common_core: ROS-free too).
add_library(rescue_explore_node_options src/node_options.cpp)
target_include_directories(rescue_explore_node_options PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(rescue_explore_node_options PUBLIC rescue_explore_core ${catkin_LIBRARIES})
target_compile_options(rescue_explore_node_options PRIVATE -fPIC)

# Nodelets: thin glue between messages, parameters and the core.
add_library(rescue_explore_nodelets src/nodelets/local_explorer_nodelet.cpp src/nodelets/topo_map_nodelet.cpp
  src/nodelets/monitoring_agent_nodelet.cpp)
target_include_directories(rescue_explore_nodelets PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(rescue_explore_nodelets rescue_explore_core rescue_explore_node_options ${catkin_LIBRARIES})
add_dependencies(rescue_explore_nodelets ${catkin_EXPORTED_TARGETS})

install(TARGETS rescue_explore_core rescue_explore_node_options rescue_explore_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_explore_core test/gtest_main.cpp test/test_multi_robot_planning.cpp
    test/test_local_exploration.cpp test/test_pose_memory.cpp test/test_topological_map.cpp
    test/test_local_explorer.cpp test/test_monitoring_agent.cpp)
  target_link_libraries(test_explore_core rescue_explore_core)
  catkin_add_gtest(test_explore_node_options test/gtest_main.cpp test/test_node_options.cpp)
  target_link_libraries(test_explore_node_options rescue_explore_node_options)
  target_compile_definitions(test_explore_node_options PRIVATE RESCUE_EXPLORE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()
