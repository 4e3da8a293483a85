cmake_minimum_required(VERSION 3.10)
project(rescue_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib rosbag rescue_msgs rescue_common sensor_msgs nav_msgs geometry_msgs tf2_geometry_msgs
  visualization_msgs rosgraph_msgs tf2 tf2_ros tf2_msgs std_srvs diagnostic_updater roslib)
find_package(urdfdom REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rescue_sim_core
  CATKIN_DEPENDS rescue_msgs sensor_msgs nav_msgs geometry_msgs visualization_msgs)

# ROS-free core: the world, agents, sensors. OpenCV reads map images and gives the distance transform; yaml-cpp reads scenarios.
# urdfdom reads the robots' sensor mounts from their URDFs (rescue_description).
add_library(rescue_sim_core src/map.cpp src/scenario.cpp src/wheel_ground.cpp src/planner.cpp src/simulator.cpp src/render.cpp src/node_options.cpp
  src/robot_description.cpp)
target_include_directories(rescue_sim_core PUBLIC include)
target_include_directories(rescue_sim_core PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(rescue_sim_core PUBLIC ${OpenCV_LIBS} yaml-cpp rescue_common_core PRIVATE ${urdfdom_LIBRARIES})
target_compile_definitions(rescue_sim_core PRIVATE RESCUE_SIM_TEXTURE_DIR="${PROJECT_SOURCE_DIR}/textures")

# ROS bridge: core outputs -> messages, shared by the nodelet and the bag recorder.
add_library(rescue_sim_ros src/ros/ros_bridge.cpp)
target_include_directories(rescue_sim_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(rescue_sim_ros rescue_sim_core ${catkin_LIBRARIES})
add_dependencies(rescue_sim_ros ${catkin_EXPORTED_TARGETS})

add_library(rescue_sim_nodelets src/nodelets/simulator_nodelet.cpp)
target_link_libraries(rescue_sim_nodelets rescue_sim_ros ${catkin_LIBRARIES})

# Runs a scenario as fast as possible straight into a bag, without a ROS master (deterministic data for tests).
add_executable(record_scenario src/ros/record_scenario.cpp)
target_link_libraries(record_scenario rescue_sim_ros ${catkin_LIBRARIES})

# Real-time factor of the core alone and with message conversion (bench/sim_realtime_factor runs it).
add_executable(sim_speed src/ros/sim_speed.cpp)
target_link_libraries(sim_speed rescue_sim_ros ${catkin_LIBRARIES})

# Labelled wheel data of the six slip situations of thesis Table 3.1 (rescue_slam/scripts/train_slip_classifier.py).
add_executable(slip_dataset src/tools/slip_dataset.cpp)
target_link_libraries(slip_dataset rescue_sim_core)

# Side-camera sequences of the Lurker with labels (rescue_slam visual odometry training and bench/visual_odometry).
add_executable(vo_dataset src/tools/vo_dataset.cpp)
target_link_libraries(vo_dataset rescue_sim_core)

# Labelled colour/thermal scenes of victims and fakes (rescue_victim's training data and bench/victim_detection).
add_executable(victim_dataset src/tools/victim_dataset.cpp)
target_link_libraries(victim_dataset rescue_sim_core)

install(TARGETS rescue_sim_core rescue_sim_ros rescue_sim_nodelets record_scenario sim_speed slip_dataset vo_dataset victim_dataset
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/radio_gate DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config scenarios maps launch rviz textures DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_sim_core test/gtest_main.cpp test/test_map.cpp test/test_simulator.cpp test/test_wheel_ground.cpp test/test_scenarios.cpp
    test/test_robot_description.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/test)
  target_link_libraries(test_sim_core rescue_sim_core)
  target_compile_definitions(test_sim_core PRIVATE RESCUE_SIM_DIR="${PROJECT_SOURCE_DIR}"
    RESCUE_DESCRIPTION_DIR="${PROJECT_SOURCE_DIR}/../rescue_description")
  # Same seed -> byte-identical bag: record a short scenario twice and compare the files.
  catkin_run_tests_target("pytest" determinism "pytest-determinism.xml"
    COMMAND "env RECORD_SCENARIO=$<TARGET_FILE:record_scenario> SIM_DIR=${PROJECT_SOURCE_DIR} ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-determinism.xml ${PROJECT_SOURCE_DIR}/test/test_determinism.py"
    DEPENDENCIES record_scenario)
  add_rostest(test/topic_rates.test DEPENDENCIES rescue_sim_nodelets)
endif()
