<?xml version="1.0"?>
<package format="2">
  <name>rescue_gui</name>
  <version>0.1.0</version>
  <description>rviz panels and displays recreating RoboGui (operator) and IncidentCommander (command post).</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
