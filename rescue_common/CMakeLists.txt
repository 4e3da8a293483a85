cmake_minimum_required(VERSION 3.10)
project(rescue_common)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp geometry_msgs nav_msgs tf2 tf2_geometry_msgs rescue_msgs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rescue_common_core rescue_common_ros
  CATKIN_DEPENDS roscpp geometry_msgs nav_msgs tf2 tf2_geometry_msgs rescue_msgs
  DEPENDS EIGEN3)

# ROS-free: SE(2) helpers (header only), the team file, typed parameter sets. Eigen and yaml-cpp only.
add_library(rescue_common_core src/team.cpp src/parameters.cpp)
target_include_directories(rescue_common_core PUBLIC include)
target_link_libraries(rescue_common_core PUBLIC Eigen3::Eigen yaml-cpp)
target_compile_options(rescue_common_core PRIVATE -fPIC)

# ROS side: loading a node's private parameters through its parameter set; frames and conversions are headers.
add_library(rescue_common_ros src/ros_parameters.cpp)
add_dependencies(rescue_common_ros ${catkin_EXPORTED_TARGETS})
target_include_directories(rescue_common_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(rescue_common_ros PUBLIC rescue_common_core ${catkin_LIBRARIES})

install(TARGETS rescue_common_core rescue_common_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_rescue_common test/gtest_main.cpp test/test_parameters.cpp test/test_se2.cpp test/test_team.cpp)
  target_link_libraries(test_rescue_common rescue_common_core)
endif()
