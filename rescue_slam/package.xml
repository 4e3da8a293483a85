<?xml version="1.0"?>
<package format="2">
  <name>rescue_slam</name>
  <version>0.1.0</version>
  <description>Pose tracking (Kalman dead reckoning, slip-aware wheel odometry, scan matching, visual odometry,
    pedestrian dead reckoning) and RFID-SLAM of the rescue stack: a ROS-free core library and thin nodelets.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rescue_msgs</depend>
  <depend>rescue_common</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>diagnostic_updater</depend>
  <build_depend>eigen</build_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
  <depend>yaml-cpp</depend>
  <depend>sqlite3</depend>
  <depend>visualization_msgs</depend>
</package>
