<?xml version="1.0"?>
<package format="2">
  <name>rescue_mapping</name>
  <version>0.1.0</version>
  <description>Occupancy grids, real-time elevation maps, OctoMap 3D maps and a globally consistent elevation map anchored to the RFID graph.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rescue_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>std_srvs</depend>
  <depend>rescue_slam</depend>
  <depend>pcl_conversions</depend>
  <depend>rescue_common</depend>
  <depend>eigen</depend>
  <depend>octomap</depend>
  <depend>libpcl-all-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
