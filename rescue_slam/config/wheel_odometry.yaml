# Parameters of the wheel_odometry nodelet (rescue_slam/WheelOdometry). Defaults equal WheelOdometryOptions.
wheel_base: 0.36                    # m, left-right wheel distance of the Zerg
imu_timeout: 0.2                    # s, an older IMU yaw is stale: the rotation then comes from the wheels
max_wheel_speed: 3.0                # m/s, larger tick jumps are corrupt samples and are dropped
wheel_rotation_variance_factor: 25.0  # variance of a wheel-derived rotation relative to the IMU's
sigma_d: 0.00816                    # m/sqrt(m), distance noise without slip (thesis 3.3)
sigma_alpha: 0.02                   # rad/sqrt(rad), rotation noise per radian turned
sigma_alpha_floor: 0.0005           # rad per increment (0.03 deg; at 20 Hz about 1 deg per minute)
sigma_d_slip: 0.2472                # m/sqrt(m), distance noise while slipping (thesis 3.3, 24.72 cm/m)
# slip_model: path of the decision tree (YAML by scripts/train_slip_classifier.py); zerg.launch sets
# $(find rescue_slam)/config/slip_tree.yaml. Unset: no slip detection (mean wheel travel always).
slip_speed_window: 5                # encoder samples averaged before the classifier (250 ms at 20 Hz)
slip_vote_window: 5                 # majority filter: slip when slip_vote_needed of the last slip_vote_window say so
slip_vote_needed: 3
# The IMU yaw through a gyro + compass filter (rescue_slam/heading_filter.h): a compass jump the gyro does not see
# (steel, cables: a magnetic disturbance) is rejected and the rotation comes from the gyro through it.
heading_filter: true
compass_sigma_deg: 0.5              # deg, noise of one IMU yaw (the Xsens's fused heading)
gyro_noise_density: 0.001           # rad/sqrt(s), heading random walk from the gyro's noise
gyro_bias_random_walk: 0.0001       # rad/s/sqrt(s), drift of the gyro bias
heading_gate_sigmas: 4.0            # a yaw this many innovation sigmas off the gyro's prediction is rejected
min_magnetic_disturbance: 0.1       # s of rejection before the compass counts as disturbed (diagnostics)
max_magnetic_disturbance: 120.0     # s, after this much rejection the compass is taken again
