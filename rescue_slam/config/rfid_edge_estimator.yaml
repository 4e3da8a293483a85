# Parameters of the rfid_edge_estimator nodelet (rescue_slam/RfidEdgeEstimator). Defaults equal
# RfidEdgeEstimatorOptions and MotionNoiseOptions.
rearm_distance: 0.4           # m of travel before the tag last read may close an edge again (2 d_M, robot; SPEC 3.6)
# Noise of increments that arrive without a covariance:
sigma_d: 0.00816              # m/sqrt(m)
sigma_alpha: 0.02             # rad/sqrt(rad)
sigma_alpha_floor: 0.0005     # rad per increment
