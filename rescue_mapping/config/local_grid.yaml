# Parameters of the local_grid nodelet (rescue_mapping/LocalGrid); thesis 6.2.1, SPEC 4.1-4.2.
resolution: 0.04        # m per cell
size: 4.0               # m, side of the square grid centred on the robot
p_occupied: 0.8         # inverse sensor model at the beam end (eq 5.2)
p_free: 0.2             # before the end
log_odds_clamp: 5.0
inflation_sigma: 0.2    # m, Gaussian of the planning copy local_costmap (about half the robot's width)
publish_period: 0.5     # s (ROS time) between local_grid / local_costmap messages
max_tf_wait: 1.0        # s a scan waits for the odometry at its stamp
odom_frame: odom
annotations_topic: /station/map_annotations  # operators' marks (rescue_msgs/MapAnnotationArray) burnt into local_costmap ("": none)
map_frame: map          # their frame; taken into odom through tf
hazard_cost: 70         # 0..100, the least cost of a cell in a HAZARD area
