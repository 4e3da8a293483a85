<?xml version="1.0"?>
<package format="2">
  <name>rescue_victim</name>
  <version>0.1.0</version>
  <description>Victim detection: colour, thermal, motion and face evidence fused in a Markov random field whose
    edge types are selected by a genetic algorithm (thesis ch. 7).</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rescue_msgs</depend>
  <depend>rescue_common</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>diagnostic_updater</depend>
  <depend>sqlite3</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>boost</depend>
  <depend>glpk</depend>
  <exec_depend>opencv-data</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rescue_launch</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>rescue_sim</test_depend>
  <test_depend>rescue_description</test_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
