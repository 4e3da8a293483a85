<?xml version="1.0"?>
<package format="2">
  <name>rescue_sim</name>
  <version>0.1.0</version>
  <description>Deterministic multi-agent disaster-area simulator: building map, height field, RFID tags with memory,
    victims and fake evidence, slippery and magnetic zones, radio with wall attenuation; Zerg, Lurker and pedestrian
    agents publishing the stack's sensor topics, ground truth under /sim, and /clock.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>rescue_msgs</depend>
  <depend>rescue_common</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_updater</depend>
  <depend>yaml-cpp</depend>
  <depend>liburdfdom-dev</depend>
  <depend>roslib</depend>
  <exec_depend>rescue_description</exec_depend>
  <depend>libopencv-dev</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
