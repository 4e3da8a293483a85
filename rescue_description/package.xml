<?xml version="1.0"?>
<package format="2">
  <name>rescue_description</name>
  <version>0.1.0</version>
  <description>Robot descriptions (URDF) of the Zerg, the Lurker and a first responder: every sensor frame the stack
    uses, the Lurker's flipper and laser-tilt joints; the one source of the sensor extrinsics, read by
    robot_state_publisher and by rescue_sim. A calibration file per robot overrides the nominal mounts.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>python3-lxml</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>liburdfdom-tools</test_depend>
</package>
