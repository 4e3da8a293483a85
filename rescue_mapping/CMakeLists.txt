cmake_minimum_required(VERSION 3.10)
project(rescue_mapping)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib rescue_msgs nav_msgs geometry_msgs sensor_msgs
  visualization_msgs tf2 tf2_ros tf2_eigen tf2_geometry_msgs diagnostic_updater pcl_conversions rescue_common rescue_slam std_srvs)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(octomap REQUIRED)
find_package(PCL REQUIRED COMPONENTS common)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rescue_mapping_core rescue_mapping_images rescue_mapping_annotations
  CATKIN_DEPENDS rescue_msgs nav_msgs geometry_msgs sensor_msgs
  DEPENDS EIGEN3)

# ROS-free core: Eigen (and rescue_common_core for the parameter sets) only. Nothing in src/ outside src/nodelets may include a ROS header.
add_library(rescue_mapping_core
  src/occupancy_grid.cpp
  src/elevation_map.cpp
  src/pose3d_tracker.cpp
  src/global_elevation.cpp
  src/elevation_mapper.cpp
  src/node_options.cpp)
target_include_directories(rescue_mapping_core PUBLIC include)
target_link_libraries(rescue_mapping_core PUBLIC Eigen3::Eigen rescue_common_core)

# Operators' map annotations (yaml-cpp for their file), apart so that the core stays Eigen-only.
find_package(yaml-cpp REQUIRED)
add_library(rescue_mapping_annotations src/map_annotations.cpp)
target_include_directories(rescue_mapping_annotations PUBLIC include)
target_link_libraries(rescue_mapping_annotations PUBLIC Eigen3::Eigen yaml-cpp)
target_compile_options(rescue_mapping_annotations PRIVATE -fPIC)

# Map images (OpenCV), apart so that the core stays Eigen-only.
add_library(rescue_mapping_images src/map_images.cpp)
target_include_directories(rescue_mapping_images PUBLIC include ${OpenCV_INCLUDE_DIRS})
target_link_libraries(rescue_mapping_images PUBLIC rescue_mapping_core ${OpenCV_LIBS})

# Nodelets: thin glue between messages, parameters and the core.
add_library(rescue_mapping_nodelets
  src/nodelets/elevation_mapper_nodelet.cpp
  src/nodelets/local_grid_nodelet.cpp
  src/nodelets/global_grid_nodelet.cpp
  src/nodelets/octomap_builder_nodelet.cpp
  src/nodelets/map_annotations_nodelet.cpp)
target_include_directories(rescue_mapping_nodelets PRIVATE include ${catkin_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(rescue_mapping_nodelets PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(rescue_mapping_nodelets rescue_mapping_core rescue_mapping_images rescue_mapping_annotations ${catkin_LIBRARIES} ${PCL_LIBRARIES} ${OCTOMAP_LIBRARIES})
add_dependencies(rescue_mapping_nodelets ${catkin_EXPORTED_TARGETS})

# Renders a CARMEN laser log (its FLASER poses, e.g. a corrected log) into an occupancy grid: PNG, PGM + YAML.
add_executable(render_laser_log src/tools/render_laser_log.cpp)
target_link_libraries(render_laser_log rescue_mapping_images)

install(TARGETS rescue_mapping_core rescue_mapping_images rescue_mapping_annotations rescue_mapping_nodelets render_laser_log
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/mark_areas.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_occupancy_grid test/test_occupancy_grid.cpp test/gtest_main.cpp)
  target_link_libraries(test_occupancy_grid rescue_mapping_core)
  catkin_add_gtest(test_elevation_map test/test_elevation_map.cpp test/test_elevation_mapper.cpp test/gtest_main.cpp)
  target_link_libraries(test_elevation_map rescue_mapping_core)
  catkin_add_gtest(test_map_annotations test/test_map_annotations.cpp test/gtest_main.cpp)
  target_link_libraries(test_map_annotations rescue_mapping_annotations)
  catkin_add_gtest(test_mapping_node_options test/test_node_options.cpp test/gtest_main.cpp)
  target_link_libraries(test_mapping_node_options rescue_mapping_core)
  target_compile_definitions(test_mapping_node_options PRIVATE RESCUE_MAPPING_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  find_package(rostest REQUIRED)
  add_rostest(test/map_annotations.test DEPENDENCIES rescue_mapping_nodelets)
endif()
