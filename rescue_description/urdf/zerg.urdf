<?xml version="1.0"?>
<!-- The Zerg (thesis 2.5.2): hand-built 4WD skid-steered robot. base_link lies on the ground between the axles
     (REP 105: x forward, z up); every sensor the stack uses is a frame here, mounted by a fixed joint whose origin
     is the sensor's nominal pose. The thesis gives no dimensions: the sizes below are a plausible indoor build
     (wheel base 0.36 m as the simulator's encoder model), the mounts are the ones rescue_sim simulates (it reads them
     from this file). A real robot's measured mounts go into a calibration file (doc/calibration in the README),
     not into this file. -->
<robot name="zerg">
  <material name="chassis"><color rgba="0.55 0.55 0.6 1"/></material>
  <material name="wheel"><color rgba="0.1 0.1 0.1 1"/></material>
  <material name="sensor"><color rgba="0.15 0.3 0.8 1"/></material>
  <material name="rfid"><color rgba="0.9 0.6 0.1 1"/></material>

  <link name="base_link"/>

  <link name="chassis">
    <visual><origin xyz="0 0 0.12"/><geometry><box size="0.46 0.28 0.12"/></geometry><material name="chassis"/></visual>
    <collision><origin xyz="0 0 0.12"/><geometry><box size="0.46 0.28 0.12"/></geometry></collision>
  </link>
  <joint name="chassis_joint" type="fixed">
    <parent link="base_link"/><child link="chassis"/>
  </joint>

  <!-- Four wheels, each with its own motor and encoder (the slip detector's four readings). Fixed here: the
       encoders' ticks go to the wheel odometry, not to tf. -->
  <link name="wheel_front_left">
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.065" length="0.05"/></geometry><material name="wheel"/></visual>
  </link>
  <joint name="wheel_front_left_joint" type="fixed">
    <parent link="base_link"/><child link="wheel_front_left"/><origin xyz="0.16 0.18 0.065"/>
  </joint>
  <link name="wheel_front_right">
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.065" length="0.05"/></geometry><material name="wheel"/></visual>
  </link>
  <joint name="wheel_front_right_joint" type="fixed">
    <parent link="base_link"/><child link="wheel_front_right"/><origin xyz="0.16 -0.18 0.065"/>
  </joint>
  <link name="wheel_rear_left">
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.065" length="0.05"/></geometry><material name="wheel"/></visual>
  </link>
  <joint name="wheel_rear_left_joint" type="fixed">
    <parent link="base_link"/><child link="wheel_rear_left"/><origin xyz="-0.16 0.18 0.065"/>
  </joint>
  <link name="wheel_rear_right">
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.065" length="0.05"/></geometry><material name="wheel"/></visual>
  </link>
  <joint name="wheel_rear_right_joint" type="fixed">
    <parent link="base_link"/><child link="wheel_rear_right"/><origin xyz="-0.16 -0.18 0.065"/>
  </joint>

  <!-- Hokuyo URG-04LX (indoor build; a Sick S300 outdoors, same frame): the scan-matching laser, level. -->
  <link name="laser">
    <visual><origin xyz="0 0 -0.035"/><geometry><box size="0.05 0.05 0.07"/></geometry><material name="sensor"/></visual>
  </link>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/><child link="laser"/><origin xyz="0.1 0 0.3"/>
  </joint>

  <!-- Xsens MTi, on a mast away from the motors' magnetic fields (thesis 2.1). -->
  <link name="imu">
    <visual><geometry><box size="0.058 0.058 0.033"/></geometry><material name="sensor"/></visual>
  </link>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/><child link="imu"/><origin xyz="0 0 0.15"/>
  </joint>

  <!-- Colour camera (Sony DFW-V500) and ThermalEye side by side, looking ahead (x forward, body convention). -->
  <link name="camera_color">
    <visual><geometry><box size="0.06 0.05 0.05"/></geometry><material name="sensor"/></visual>
  </link>
  <joint name="camera_color_joint" type="fixed">
    <parent link="base_link"/><child link="camera_color"/><origin xyz="0.15 0 0.5"/>
  </joint>
  <link name="camera_thermal">
    <visual><geometry><box size="0.04 0.04 0.04"/></geometry><material name="sensor"/></visual>
  </link>
  <joint name="camera_thermal_joint" type="fixed">
    <parent link="base_link"/><child link="camera_thermal"/><origin xyz="0.15 0 0.5"/>
  </joint>

  <!-- RFID reader antenna under the chassis, 2 cm above the floor where the tags lie; the releaser drops them
       through the chassis onto the floor under the antenna (where the simulator puts them). -->
  <link name="rfid_antenna">
    <visual><geometry><box size="0.16 0.16 0.005"/></geometry><material name="rfid"/></visual>
  </link>
  <joint name="rfid_antenna_joint" type="fixed">
    <parent link="base_link"/><child link="rfid_antenna"/><origin xyz="0 0 0.02"/>
  </joint>
  <link name="tag_releaser">
    <visual><geometry><box size="0.06 0.1 0.08"/></geometry><material name="rfid"/></visual>
  </link>
  <joint name="tag_releaser_joint" type="fixed">
    <parent link="base_link"/><child link="tag_releaser"/><origin xyz="0 0 0.12"/>
  </joint>
</robot>
