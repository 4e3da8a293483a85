<?xml version="1.0"?>
<!-- The Lurker (thesis 2.5.1): tracked robot on the Tarantula R/C base, for stairs, ramps and step fields. base_link
     lies on the ground under the middle of the tracks (REP 105). Two Hokuyo URGs: "laser" level for scan matching,
     "laser_tilt" on a pitch servo for elevation mapping (35 deg down in use); four flippers on two axes turn through
     360 deg. The three movable joints are fed by sensor_msgs/JointState on <robot>/joint_states (the MCU driver, or
     rescue_sim): laser_tilt_joint positive = pitched down, the flipper joints positive = tips raised (McuState's
     conventions). Sizes are a plausible build (the thesis gives none); the mounts are the ones rescue_sim simulates
     (it reads them from this file). A real robot's measured mounts go into a calibration file, not into this file. -->
<robot name="lurker">
  <material name="chassis"><color rgba="0.35 0.4 0.3 1"/></material>
  <material name="track"><color rgba="0.1 0.1 0.1 1"/></material>
  <material name="sensor"><color rgba="0.15 0.3 0.8 1"/></material>
  <material name="rfid"><color rgba="0.9 0.6 0.1 1"/></material>

  <link name="base_link"/>

  <link name="chassis">
    <visual><origin xyz="0 0 0.1"/><geometry><box size="0.5 0.26 0.1"/></geometry><material name="chassis"/></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.5 0.26 0.1"/></geometry></collision>
  </link>
  <joint name="chassis_joint" type="fixed">
    <parent link="base_link"/><child link="chassis"/>
  </joint>
  <link name="track_left">
    <visual><origin xyz="0 0 0.06"/><geometry><box size="0.5 0.07 0.12"/></geometry><material name="track"/></visual>
  </link>
  <joint name="track_left_joint" type="fixed">
    <parent link="base_link"/><child link="track_left"/><origin xyz="0 0.165 0"/>
  </joint>
  <link name="track_right">
    <visual><origin xyz="0 0 0.06"/><geometry><box size="0.5 0.07 0.12"/></geometry><material name="track"/></visual>
  </link>
  <joint name="track_right_joint" type="fixed">
    <parent link="base_link"/><child link="track_right"/><origin xyz="0 -0.165 0"/>
  </joint>

  <!-- Flippers: one axis at each end of the tracks, a pair of flippers on each axis (drawn as one box outside each
       track). The front pair points forward, the rear pair backward, level with the tracks at 0. -->
  <link name="front_flippers">
    <visual><origin xyz="0.13 0.23 0"/><geometry><box size="0.26 0.04 0.06"/></geometry><material name="track"/></visual>
    <visual><origin xyz="0.13 -0.23 0"/><geometry><box size="0.26 0.04 0.06"/></geometry><material name="track"/></visual>
  </link>
  <joint name="front_flipper_joint" type="continuous">
    <parent link="base_link"/><child link="front_flippers"/><origin xyz="0.22 0 0.06"/><axis xyz="0 -1 0"/>
  </joint>
  <link name="rear_flippers">
    <visual><origin xyz="-0.13 0.23 0"/><geometry><box size="0.26 0.04 0.06"/></geometry><material name="track"/></visual>
    <visual><origin xyz="-0.13 -0.23 0"/><geometry><box size="0.26 0.04 0.06"/></geometry><material name="track"/></visual>
  </link>
  <joint name="rear_flipper_joint" type="continuous">
    <parent link="base_link"/><child link="rear_flippers"/><origin xyz="-0.22 0 0.06"/><axis xyz="0 1 0"/>
  </joint>

  <!-- Scan-matching Hokuyo, level. -->
  <link name="laser">
    <visual><origin xyz="0 0 -0.035"/><geometry><box size="0.05 0.05 0.07"/></geometry><material name="sensor"/></visual>
  </link>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/><child link="laser"/><origin xyz="0.1 0 0.3"/>
  </joint>

  <!-- Elevation Hokuyo on its tilt servo (pitch, 90 deg of travel: level to straight down). -->
  <link name="laser_tilt">
    <visual><geometry><box size="0.05 0.05 0.07"/></geometry><material name="sensor"/></visual>
  </link>
  <joint name="laser_tilt_joint" type="revolute">
    <parent link="base_link"/><child link="laser_tilt"/><origin xyz="0.2 0 0.45"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5708" effort="1" velocity="2"/>
  </joint>

  <link name="imu">
    <visual><geometry><box size="0.058 0.058 0.033"/></geometry><material name="sensor"/></visual>
  </link>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/><child link="imu"/><origin xyz="0 0 0.15"/>
  </joint>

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

  <!-- Logitech QuickCam Pro 4000 for visual odometry (thesis 3.4): looking to the left, pitched 0.6 rad down onto
       the floor beside the robot (x along the optical axis, body convention). -->
  <link name="camera_side">
    <visual><geometry><box size="0.04 0.06 0.04"/></geometry><material name="sensor"/></visual>
  </link>
  <joint name="camera_side_joint" type="fixed">
    <parent link="base_link"/><child link="camera_side"/><origin xyz="0 0.15 0.3" rpy="0 0.6 1.5707963267948966"/>
  </joint>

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
