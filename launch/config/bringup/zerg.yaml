# What a Zerg's nodes need to run (rescue_launch's bringup_check): names relative to the agent's namespace; rates in
# Hz of ROS time (min_rate 0: an event topic, a publisher is enough); max_age in s before a topic or a moving
# transform counts as stale (0: a moving transform never does).
frames:              # base_link -> each, from robot_state_publisher (rescue_description)
  base: base_link
  sensors: [laser, imu, rfid_antenna, tag_releaser, camera_color, camera_thermal]
  odometry: odom     # odom -> base_link, from the pose tracker (scan matcher or dead reckoning)
  max_age: 3.0      # s; also covers the checker's own tf lag on a busy machine
topics:
  scan: {type: sensor_msgs/LaserScan, min_rate: 5.0}
  imu/data: {type: sensor_msgs/Imu, min_rate: 50.0}
  wheel_encoders: {type: rescue_msgs/WheelEncoders, min_rate: 10.0}
  mcu_state: {type: rescue_msgs/McuState, min_rate: 5.0}
  rfid/detections: {type: rescue_msgs/RfidDetection, min_rate: 0.0}
  camera_color/image_raw: {type: sensor_msgs/Image, min_rate: 1.0, optional: true}
  camera_thermal/image_raw: {type: sensor_msgs/Image, min_rate: 1.0, optional: true}
  odom: {type: nav_msgs/Odometry, min_rate: 5.0}
services: [deploy_tag, rfid/read, rfid/write]
