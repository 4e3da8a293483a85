cmake_minimum_required(VERSION 3.10)
project(rescue_explore)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(Boost REQUIRED)  # Boost.CRC (header only) for the tag sections' CRC

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rescue_explore_core
  DEPENDS EIGEN3)

# ROS-free core: the standard library and Eigen. Nothing in src/ outside src/nodelets may include a ROS header.
add_library(rescue_explore_core
  src/graph.cpp
  src/multi_robot_planning.cpp
  src/local_navigation.cpp
  src/pose_memory.cpp
  src/deployment.cpp
  src/topological_map.cpp)
target_include_directories(rescue_explore_core PUBLIC include ${Boost_INCLUDE_DIRS})
target_link_libraries(rescue_explore_core PUBLIC Eigen3::Eigen)
target_compile_options(rescue_explore_core PRIVATE -fPIC)

install(TARGETS rescue_explore_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_explore_core test/gtest_main.cpp test/test_multi_robot_planning.cpp
    test/test_local_exploration.cpp test/test_pose_memory.cpp test/test_topological_map.cpp)
  target_link_libraries(test_explore_core rescue_explore_core)
endif()
