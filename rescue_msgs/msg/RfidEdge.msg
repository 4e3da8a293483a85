# An edge of the RFID graph: the displacement between two tags as estimated by one agent's pose tracking (thesis 4.3).
uint8 ODOMETRY = 0          # integrated pose-tracking displacement between consecutive tags
uint8 LOOP = 1              # re-detection of a tag by the RFID sensor model (eq 4.46)
string agent                # agent that estimated the edge
string from_uid             # tag UID at the start of the edge
string to_uid               # tag UID at the end of the edge
uint32 counter              # DRFID-SLAM: value of the managing tag's counter when the edge was written (0 if unused)
geometry_msgs/Pose2D displacement   # pose of to_uid in the frame of from_uid: x, y in m, theta in rad
float64[9] covariance       # 3x3 row-major covariance of (x, y, theta): m^2, m*rad, rad^2
time t_from                 # time the agent read from_uid
time t_to                   # time the agent read to_uid
uint8 kind                  # ODOMETRY or LOOP
