<?xml version="1.0"?>
<package format="2">
  <name>rescue_gui</name>
  <version>0.1.0</version>
  <description>rviz panels and a tool recreating RoboGui (one robot: camera, head-up display, driving, e-stop) and
    IncidentCommander (the team, high-level commands, targets on the map, victim review) of thesis 2.5.3.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rviz</depend>
  <depend>pluginlib</depend>
  <depend>rescue_msgs</depend>
  <depend>rescue_common</depend>
  <depend>rescue_drivers</depend>
  <depend>rescue_mapping</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>qtbase5-dev</depend>
  <depend>eigen</depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <export>
    <rviz plugin="${prefix}/plugin_description.xml"/>
  </export>
</package>
