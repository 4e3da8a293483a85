<?xml version="1.0"?>
<package format="2">
  <name>rescue_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and actions of the rescue stack. Every field is documented with its unit and frame.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>actionlib_msgs</depend>
  <test_depend>rosunit</test_depend>
</package>
