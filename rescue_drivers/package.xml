<?xml version="1.0"?>
<package format="2">
  <name>rescue_drivers</name>
  <version>0.1.0</version>
  <description>Device drivers (nodelets) with ROS-free protocol libraries and device emulators: Hokuyo URG-04LX (SCIP 2.0), Xsens MTi (Xbus), ISO 15693 RFID reader, joypad and teleop, the CardS12 MCU, the ThermalEye IR camera (V4L2 or file source).</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>rescue_common</depend>
  <depend>rescue_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>camera_calibration_parsers</depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
