# What a Lurker's nodes need (rescue_launch's bringup_check); see zerg.yaml for the fields.
frames:
  base: base_link
  sensors: [laser, laser_tilt, imu, rfid_antenna, tag_releaser, camera_color, camera_thermal, camera_side,
            front_flippers, rear_flippers]
  odometry: odom
  max_age: 3.0      # s; also covers the checker's own tf lag on a busy machine
topics:
  scan: {type: sensor_msgs/LaserScan, min_rate: 5.0}
  scan_tilt: {type: sensor_msgs/LaserScan, min_rate: 5.0}
  imu/data: {type: sensor_msgs/Imu, min_rate: 50.0}
  mcu_state: {type: rescue_msgs/McuState, min_rate: 5.0}
  joint_states: {type: sensor_msgs/JointState, min_rate: 5.0}
  rfid/detections: {type: rescue_msgs/RfidDetection, min_rate: 0.0}
  camera_side/image_raw: {type: sensor_msgs/Image, min_rate: 5.0}
  camera_color/image_raw: {type: sensor_msgs/Image, min_rate: 1.0, optional: true}
  camera_thermal/image_raw: {type: sensor_msgs/Image, min_rate: 1.0, optional: true}
  odom: {type: nav_msgs/Odometry, min_rate: 5.0}
services: [deploy_tag, rfid/read, rfid/write]
