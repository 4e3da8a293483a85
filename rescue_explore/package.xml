<?xml version="1.0"?>
<package format="2">
  <name>rescue_explore</name>
  <version>0.1.0</version>
  <description>RFID-coordinated multi-robot exploration: local exploration, tag deployment, topological map, global task assignment and multi-robot path planning.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
