<?xml version="1.0"?>
<package format="2">
  <name>rescue_drivers</name>
  <version>0.1.0</version>
  <description>Device drivers of the rescue robots (CardS12 MCU, Hokuyo URG-04LX, Xsens MTi/MTx, ThermalEye, ISO 15693 RFID reader, joypad), each a ROS-free protocol library, a nodelet and a device emulator.</description>
  <maintainer email="rescue-stack@example.org">Rescue stack maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
