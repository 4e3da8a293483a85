<?xml version="1.0"?>
<package format="2">
  <name>rescue_sim</name>
  <version>0.1.0</version>
  <description>Deterministic multi-agent disaster-area simulator: building map, height field, RFID tags, victims, robots and pedestrians with the stack's sensor topics and ground truth.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
