<?xml version="1.0"?>
<package format="2">
  <name>rescue_command</name>
  <version>0.1.0</version>
  <description>The command post as a service: the GPX rescue-protocol server for the responders' wearables
    (thesis 8.2, appendix 10.1), the durable mission store (SQLite), the wearable client, and their bridge to ROS.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rescue_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-aiohttp</exec_depend>
  <exec_depend>python3-lxml</exec_depend>
  <exec_depend>python3-xmlschema</exec_depend>
  <exec_depend>python3-gpxpy</exec_depend>
  <exec_depend>python3-requests</exec_depend>
  <exec_depend>python3-geographiclib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
