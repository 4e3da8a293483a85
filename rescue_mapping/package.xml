<?xml version="1.0"?>
<package format="2">
  <name>rescue_mapping</name>
  <version>0.1.0</version>
  <description>Occupancy grids, real-time elevation maps, OctoMap 3D maps and a globally consistent elevation map anchored to the RFID graph.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
