<?xml version="1.0"?>
<package format="2">
  <name>rescue_link</name>
  <version>0.1.0</version>
  <description>The team link: every agent on its own ROS master, a bridge per agent relaying a declared set of
    topics to and from the command post over MQTT (Mosquitto), with an on-disk outbox, end-to-end acknowledgements and
    once-only, in-order application, so that nothing is lost while radio is down.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>roslib</exec_depend>
  <exec_depend>rescue_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>python3-paho-mqtt</exec_depend>
  <exec_depend>mosquitto</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
