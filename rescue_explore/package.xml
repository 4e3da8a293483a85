<?xml version="1.0"?>
<package format="2">
  <name>rescue_explore</name>
  <version>0.1.0</version>
  <description>RFID-coordinated multi-robot exploration (thesis ch. 6): local navigation and exploration with the
    visited-pose memory on RFID tags, the tag deployment policy, the multi-robot topological map, and global task
    assignment with multi-robot path planning. A ROS-free core library and thin nodelets.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rescue_msgs</depend>
  <depend>rescue_common</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>actionlib</depend>
  <build_depend>eigen</build_depend>
  <build_depend>boost</build_depend>
  <test_depend>rosunit</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
