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
