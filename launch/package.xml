<?xml version="1.0"?>
<package format="2">
  <name>rescue_launch</name>
  <version>0.1.0</version>
  <description>Bringup of the rescue stack: launch files per robot type and for the command post, rviz configs and
    default parameters.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>rescue_slam</exec_depend>
  <exec_depend>rescue_sim</exec_depend>
  <exec_depend>rescue_drivers</exec_depend>
  <exec_depend>rescue_mapping</exec_depend>
  <exec_depend>rescue_explore</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rescue_gui</exec_depend>
  <exec_depend>rescue_command</exec_depend>
  <exec_depend>rescue_link</exec_depend>
  <exec_depend>rescue_description</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <test_depend>roslaunch</test_depend>
</package>
