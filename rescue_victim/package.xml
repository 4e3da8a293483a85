<?xml version="1.0"?>
<package format="2">
  <name>rescue_victim</name>
  <version>0.1.0</version>
  <description>Victim detection: colour, thermal, motion and face evidence fused in a Markov random field.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
