# What a responder's nodes need (rescue_launch's bringup_check); see zerg.yaml for the fields.
frames:
  base: base_link
  sensors: [imu, rfid_antenna]
  odometry: odom     # odom -> base_link, from pedestrian dead reckoning
  max_age: 0.0       # never stale: PDR moves the frame once per step, and a responder may stand for minutes
topics:
  imu/data: {type: sensor_msgs/Imu, min_rate: 50.0}
  rfid/detections: {type: rescue_msgs/RfidDetection, min_rate: 0.0}
  odom: {type: nav_msgs/Odometry, min_rate: 0.0}  # once per step
services: [deploy_tag, rfid/read, rfid/write]   # the wearable reader and releaser (DRFID)
