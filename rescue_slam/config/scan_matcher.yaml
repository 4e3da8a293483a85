# Parameters of the scan_matcher nodelet (rescue_slam/ScanMatcher). Defaults equal ScanMatcherOptions
# (include/rescue_slam/scan_matcher.h) and the nodelet's own.
local_map_scans: 20            # keyframe scans in the local map (thesis 3.2.2: the last n scans)
keyframe_distance: 0.20        # m travelled before a scan becomes a keyframe
keyframe_angle: 0.0873         # rad (5 deg) turned before a scan becomes a keyframe
revisit_radius: 8.0            # m: older keyframes this close join the local map (0 = purely incremental)
revisit_keyframes: 30          # at most this many of them, nearest first
archive_spacing: 0.5           # m between keyframes kept for revisits
cell_size: 0.025               # m, fine likelihood-field cell
hit_sigma: 0.04                # m, std of the fine likelihood field
coarse_cell_size: 0.05         # m, cell of the coarse field of the correlative search
coarse_hit_sigma: 0.10         # m, std of the coarse field
max_usable_range: 20.0         # m, longer readings count as far readings
point_spacing: 0.04            # m, minimum spacing of the scan points used
join_distance: 0.15            # m, consecutive map points closer than this form a wall segment
search_xy: 0.20                # m, half-width of the correlative search window
search_theta: 0.1745           # rad (10 deg), half-width in heading
search_step_theta: 0.0175      # rad (1 deg) between headings tried
search_theta_per_turn: 0.5     # rad of extra heading window per rad the odometry turned since the last scan
max_far_fraction: 0.6          # more far readings than this: odometry only (SPEC 3.3)
min_points: 20                 # fewer usable points: odometry only
min_score: 0.25                # mean likelihood (0..1) below this: odometry only
match_sigma_xy_floor: 0.005    # m, least position std of a match
match_sigma_theta_floor: 0.0017 # rad (0.1 deg), least heading std of a match
match_covariance_scale: 1.0    # multiplies the inverse-Hessian covariance of a match
residual_correlation_length: 1.0 # m: scan points this close share their errors; a match counts each such group once (0: every point)
# Noise of displacements that arrive without a covariance (as in dead_reckoning.yaml).
sigma_d: 0.00816               # m/sqrt(m)
sigma_alpha: 0.02              # rad/sqrt(rad)
sigma_alpha_floor: 0.0005      # rad per increment (0.03 deg; at 20 Hz about 1 deg per minute)
odom_frame: odom               # prefixed with the agent's namespace
base_frame: base_link          # prefixed with the agent's namespace
publish_tf: true               # broadcast odom -> base_link
laser_tf_timeout: 0.5          # s to wait for base_link -> laser before skipping a scan
max_odometry_wait: 1.0         # s: scans wait this long for odometry up to their stamp (wheel odometry lags the laser)
# The IMU's heading aids the matcher's (a matcher integrates increments, so its heading drifts; an IMU-aided one does
# not). Its heading filter as in wheel_odometry.yaml.
absolute_heading: true         # take the IMU heading on imu/data (false: increments only)
absolute_heading_gate_sigmas: 5.0 # an IMU heading this many sigmas off the matcher's is not used
imu_timeout: 0.2               # s: no IMU heading this close to a scan's stamp, no aid for that scan
heading_filter: true
compass_sigma_deg: 0.5              # deg, noise of one IMU yaw (the Xsens's fused heading)
gyro_noise_density: 0.001           # rad/sqrt(s), heading random walk from the gyro's noise
gyro_bias_random_walk: 0.0001       # rad/s/sqrt(s), drift of the gyro bias
heading_gate_sigmas: 4.0            # a yaw this many innovation sigmas off the gyro's prediction is rejected
min_magnetic_disturbance: 0.1       # s of rejection before the compass counts as disturbed (diagnostics)
max_magnetic_disturbance: 120.0     # s, after this much rejection the compass is taken again
