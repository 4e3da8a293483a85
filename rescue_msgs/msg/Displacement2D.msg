# One planar motion increment u = (d, alpha) of a pose tracker (thesis eq 3.3), with its covariance (eq 3.5).
# Producers: slip_odometry, scan_matcher, visual_odometry, pdr, simulator. Consumers: dead reckoning, RFID edge estimator.
Header header               # stamp: end of the increment; frame_id: base_link of the agent
string agent                # agent id (its namespace without slashes), e.g. "zerg1"
float64 d                   # m, distance travelled along the heading at the start of the increment (negative = backwards)
float64 alpha               # rad, heading change over the increment; if absolute_heading, the heading itself in the odom frame
bool absolute_heading       # true when alpha is an absolute heading (IMU / compass) rather than an increment
float64[4] covariance       # 2x2 row-major covariance of (d, alpha) in m^2, m*rad, rad^2; all zero = let the consumer apply its noise model
