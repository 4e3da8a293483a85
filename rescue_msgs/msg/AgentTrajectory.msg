# A full trajectory of one agent, for evaluation and display.
uint8 GROUND_TRUTH = 0
uint8 ODOMETRY = 1          # pose tracking only
uint8 CORRECTED = 2         # after RFID-SLAM correction
Header header               # frame_id of path.poses, usually map or odom_<agent>
string agent
uint8 source                # GROUND_TRUTH, ODOMETRY or CORRECTED
nav_msgs/Path path
float64[] covariance        # 9 values per pose: 3x3 row-major covariance of (x, y, theta); empty when unknown
