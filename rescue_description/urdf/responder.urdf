<?xml version="1.0"?>
<!-- A first responder (thesis ch. 3.5, 4.4): base_link on the ground under the walker (REP 105), the Xsens on the
     torso for pedestrian dead reckoning, the wearable RFID reader's antenna at the boot, where it reads the tags on
     the floor; the responder drops tags there too. Drawn as a 1.75 m cylinder. -->
<robot name="responder">
  <material name="body"><color rgba="0.95 0.45 0.1 1"/></material>
  <material name="sensor"><color rgba="0.15 0.3 0.8 1"/></material>
  <material name="rfid"><color rgba="0.9 0.6 0.1 1"/></material>
  <link name="base_link"/>
  <link name="body">
    <visual><origin xyz="0 0 0.875"/><geometry><cylinder radius="0.2" length="1.75"/></geometry><material name="body"/></visual>
  </link>
  <joint name="body_joint" type="fixed">
    <parent link="base_link"/><child link="body"/>
  </joint>
  <link name="imu">
    <visual><geometry><box size="0.058 0.058 0.033"/></geometry><material name="sensor"/></visual>
  </link>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/><child link="imu"/><origin xyz="0 0 1.1"/>
  </joint>
  <link name="rfid_antenna">
    <visual><geometry><box size="0.1 0.1 0.005"/></geometry><material name="rfid"/></visual>
  </link>
  <joint name="rfid_antenna_joint" type="fixed">
    <parent link="base_link"/><child link="rfid_antenna"/><origin xyz="0 0 0.02"/>
  </joint>
  <link name="tag_releaser"/>
  <joint name="tag_releaser_joint" type="fixed">
    <parent link="base_link"/><child link="tag_releaser"/><origin xyz="0 0 0.02"/>
  </joint>
</robot>
