<?xml version="1.0"?>
<package format="2">
  <name>rescue_common</name>
  <version>0.1.0</version>
  <description>What every package of the rescue stack uses: frame names, ROS conversions, SE(2) helpers, the team
    file parser and typed, validated parameter sets for the nodes' options. A ROS-free core (Eigen, yaml-cpp) and
    a thin ROS side.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>rescue_msgs</depend>
  <depend>yaml-cpp</depend>
  <build_depend>eigen</build_depend>
</package>
