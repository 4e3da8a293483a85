# Parameters of the visual_odometry nodelet (rescue_slam/VisualOdometry). Defaults equal VisualOdometryOptions
# (include/rescue_slam/visual_odometry.h) and the nodelet's own.
# model: the tile-coding classifier; lurker.launch sets $(find rescue_slam)/config/vo_tiles.model
#        (trained by bench/visual_odometry --retrain from rescue_sim's vo_dataset).
translational_speed: 0.25   # m/s, v_T: the Lurker's speed on its relays (eq 3.16)
max_features: 150           # KLT corners kept
min_features: 60            # re-detect corners when fewer are tracked
feature_quality: 0.01       # goodFeaturesToTrack quality level
feature_min_distance: 8.0   # px between corners
lk_window: 21               # px, pyramidal Lucas-Kanade window
lk_levels: 3                # pyramid levels
max_track_frames: 4         # a multi-frame tracking restarts after this many frames
rotation_filter: true       # Algorithm 1 (pitch rotation from climbing and flippers)
rotation_samples: 200       # random pairs of trackings
rotation_min_centres: 10    # lambda: fewer rotation centres found -> no correction
sigma_d: 0.15               # m/sqrt(m), distance noise (VO errs 13-22 cm/m in 3D, thesis Table 3.2)
sigma_alpha: 0.02           # rad/sqrt(rad), IMU turn noise
sigma_alpha_floor: 0.0005   # rad per frame
imu_timeout: 0.2            # s: an older IMU yaw is not used
# The IMU yaw through a gyro + compass filter (rescue_slam/heading_filter.h): a compass jump the gyro does not see
# (a magnetic disturbance) is rejected and the rotation comes from the gyro through it.
heading_filter: true
compass_sigma_deg: 0.5              # deg, noise of one IMU yaw (the Xsens's fused heading)
gyro_noise_density: 0.001           # rad/sqrt(s), heading random walk from the gyro's noise
gyro_bias_random_walk: 0.0001       # rad/s/sqrt(s), drift of the gyro bias
heading_gate_sigmas: 4.0            # a yaw this many innovation sigmas off the gyro's prediction is rejected
min_magnetic_disturbance: 0.1       # s of rejection before the compass counts as disturbed (diagnostics)
max_magnetic_disturbance: 120.0     # s, after this much rejection the compass is taken again
