# What a generic robot's nodes need (rescue_launch's bringup_check, generic_robot.launch); see zerg.yaml for the
# fields. The robot's own topics come in under their names (odom_topic, scan_topic); these are the stack's.
frames:
  base: base_link
  sensors: [laser]
  odometry: odom     # odom -> base_link, from the scan matcher
  max_age: 3.0      # s; also covers the checker's own tf lag on a busy machine
topics:
  scan: {type: sensor_msgs/LaserScan, min_rate: 2.0}        # relayed into the agent's frames
  displacement: {type: rescue_msgs/Displacement2D, min_rate: 2.0}  # the robot's odometry as increments
  odom: {type: nav_msgs/Odometry, min_rate: 2.0}
services: []
