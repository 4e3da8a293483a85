cmake_minimum_required(VERSION 3.10)
project(rescue_drivers)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib sensor_msgs std_msgs geometry_msgs diagnostic_updater rescue_msgs tf2_ros rescue_common
  image_transport cv_bridge camera_calibration_parsers)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rescue_drivers_core rescue_drivers_thermal rescue_drivers_node_options
  CATKIN_DEPENDS sensor_msgs)

# ROS-free protocol libraries (device and host side). Nothing in src/ outside src/nodelets and src/ros may include
# a ROS header.
add_library(rescue_drivers_core src/scip2.cpp src/iso15693.cpp src/xbus.cpp src/joystick.cpp src/serial_port.cpp src/mcu.cpp src/clock_sync.cpp
  src/serial_device.cpp src/scip2_host.cpp src/xbus_host.cpp src/iso15693_host.cpp src/mcu_host.cpp)
target_include_directories(rescue_drivers_core PUBLIC include)
target_link_libraries(rescue_drivers_core PUBLIC pthread)
target_compile_options(rescue_drivers_core PRIVATE -fPIC)
# The nodelets' options and their parameter sets (ROS-free, rescue_common_core).
add_library(rescue_drivers_node_options src/node_options.cpp)
target_link_libraries(rescue_drivers_node_options PUBLIC rescue_drivers_core rescue_common_core)
target_compile_options(rescue_drivers_node_options PRIVATE -fPIC)
# The ThermalEye's frames (OpenCV only).
add_library(rescue_drivers_thermal src/thermal_camera.cpp)
target_include_directories(rescue_drivers_thermal PUBLIC include ${OpenCV_INCLUDE_DIRS})
target_link_libraries(rescue_drivers_thermal ${OpenCV_LIBS})
target_compile_options(rescue_drivers_thermal PRIVATE -fPIC)

# Nodelets.
add_library(rescue_drivers_nodelets src/nodelets/hokuyo_nodelet.cpp src/nodelets/rfid_reader_nodelet.cpp src/nodelets/xsens_nodelet.cpp
  src/nodelets/joy_nodelet.cpp src/nodelets/teleop_nodelet.cpp src/nodelets/mcu_nodelet.cpp
  src/nodelets/thermaleye_nodelet.cpp)
target_include_directories(rescue_drivers_nodelets PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(rescue_drivers_nodelets rescue_drivers_core rescue_drivers_thermal rescue_drivers_node_options ${catkin_LIBRARIES})
add_dependencies(rescue_drivers_nodelets ${catkin_EXPORTED_TARGETS})

# Device emulators: a pseudo-terminal that speaks the device's protocol, fed by rescue_sim's topics.
add_executable(hokuyo_emulator src/ros/hokuyo_emulator.cpp)
target_include_directories(hokuyo_emulator PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(hokuyo_emulator rescue_drivers_core ${catkin_LIBRARIES} util)
add_dependencies(hokuyo_emulator ${catkin_EXPORTED_TARGETS})

add_executable(rfid_emulator src/ros/rfid_emulator.cpp)
target_include_directories(rfid_emulator PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(rfid_emulator rescue_drivers_core ${catkin_LIBRARIES} util)
add_dependencies(rfid_emulator ${catkin_EXPORTED_TARGETS})

add_executable(xsens_emulator src/ros/xsens_emulator.cpp)
target_include_directories(xsens_emulator PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(xsens_emulator rescue_drivers_core ${catkin_LIBRARIES} util)
add_dependencies(xsens_emulator ${catkin_EXPORTED_TARGETS})

add_executable(joystick_emulator src/ros/joystick_emulator.cpp)
target_include_directories(joystick_emulator PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(joystick_emulator rescue_drivers_core ${catkin_LIBRARIES})
add_dependencies(joystick_emulator ${catkin_EXPORTED_TARGETS})

add_executable(mcu_emulator src/ros/mcu_emulator.cpp)
target_include_directories(mcu_emulator PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(mcu_emulator rescue_drivers_core ${catkin_LIBRARIES} util)
add_dependencies(mcu_emulator ${catkin_EXPORTED_TARGETS})

install(TARGETS rescue_drivers_core rescue_drivers_thermal rescue_drivers_node_options rescue_drivers_nodelets hokuyo_emulator rfid_emulator xsens_emulator joystick_emulator mcu_emulator
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_scip2 test/test_scip2.cpp test/gtest_main.cpp)
  target_link_libraries(test_scip2 rescue_drivers_core)
  target_compile_definitions(test_scip2 PRIVATE TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data")
  catkin_add_gtest(test_iso15693 test/test_iso15693.cpp test/gtest_main.cpp)
  target_link_libraries(test_iso15693 rescue_drivers_core)
  target_compile_definitions(test_iso15693 PRIVATE TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data")
  catkin_add_gtest(test_xbus test/test_xbus.cpp test/gtest_main.cpp)
  target_link_libraries(test_xbus rescue_drivers_core)
  target_compile_definitions(test_xbus PRIVATE TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data")
  catkin_add_gtest(test_joystick test/test_joystick.cpp test/gtest_main.cpp)
  target_link_libraries(test_joystick rescue_drivers_core)
  catkin_add_gtest(test_mcu test/test_mcu.cpp test/gtest_main.cpp)
  target_link_libraries(test_mcu rescue_drivers_core)
  catkin_add_gtest(test_sessions test/test_sessions.cpp test/gtest_main.cpp)
  target_link_libraries(test_sessions rescue_drivers_core util)
  catkin_add_gtest(test_drivers_node_options test/test_node_options.cpp test/gtest_main.cpp)
  target_link_libraries(test_drivers_node_options rescue_drivers_node_options)
  target_compile_definitions(test_drivers_node_options PRIVATE RESCUE_DRIVERS_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  catkin_add_gtest(test_thermal_camera test/test_thermal_camera.cpp test/gtest_main.cpp)
  target_link_libraries(test_thermal_camera rescue_drivers_thermal)
  find_package(rostest REQUIRED)
  add_rostest(test/ros/hokuyo_emulated.test DEPENDENCIES rescue_drivers_nodelets hokuyo_emulator)
  add_rostest(test/ros/hokuyo_polled_emulated.test DEPENDENCIES rescue_drivers_nodelets hokuyo_emulator)
  add_rostest(test/ros/rfid_emulated.test DEPENDENCIES rescue_drivers_nodelets rfid_emulator)
  add_rostest(test/ros/xsens_emulated.test DEPENDENCIES rescue_drivers_nodelets xsens_emulator)
  add_rostest(test/ros/xsens_legacy_emulated.test DEPENDENCIES rescue_drivers_nodelets xsens_emulator)
  add_rostest(test/ros/joystick_emulated.test DEPENDENCIES rescue_drivers_nodelets joystick_emulator)
  add_rostest(test/ros/mcu_emulated.test DEPENDENCIES rescue_drivers_nodelets mcu_emulator)
  add_rostest(test/ros/thermaleye_replay.test DEPENDENCIES rescue_drivers_nodelets)
endif()
