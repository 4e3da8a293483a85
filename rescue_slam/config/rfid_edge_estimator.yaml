# Parameters of the rfid_edge_estimator nodelet (rescue_slam/RfidEdgeEstimator). Defaults equal
# RfidEdgeEstimatorOptions and MotionNoiseOptions.
rearm_distance: 0.4           # m of travel before the tag last read may close an edge again (2 d_M, robot; SPEC 3.6)
max_read_wait: 1.0            # s a tag read waits for the increment that covers its time (edges end at the read);
                              # 0: the edge ends at the last increment received (pedestrian.launch: a responder's
                              # steps come 0.5 s apart, and DRFID must write the tag while it is still in reach)
# Noise of increments that arrive without a covariance:
sigma_d: 0.00816              # m/sqrt(m)
sigma_alpha: 0.02             # rad/sqrt(rad)
sigma_alpha_floor: 0.0005     # rad per increment
