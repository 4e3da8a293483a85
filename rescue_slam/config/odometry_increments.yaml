# Parameters of the odometry_increments nodelet (rescue_slam/OdometryIncrements): a generic robot's
# nav_msgs/Odometry on odom_in -> rescue_msgs/Displacement2D on displacement.
max_step: 1.0            # m between two odometry messages: a longer jump is a reset, not motion (dropped)
max_turn: 1.57           # rad between two odometry messages: likewise
max_gap: 2.0             # s between two odometry messages: a longer gap starts over
base_frame: base_link    # frame_id of the increments, prefixed with the agent's namespace
odometry_timeout: 5.0    # s (ROS time) without any odometry before the log and diagnostics report an error
