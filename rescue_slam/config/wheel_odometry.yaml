# Parameters of the wheel_odometry nodelet (rescue_slam/WheelOdometry). Defaults equal WheelOdometryOptions.
wheel_base: 0.36                    # m, left-right wheel distance of the Zerg
imu_timeout: 0.2                    # s, an older IMU yaw is stale: the rotation then comes from the wheels
max_wheel_speed: 3.0                # m/s, larger tick jumps are corrupt samples and are dropped
wheel_rotation_variance_factor: 25.0  # variance of a wheel-derived rotation relative to the IMU's
sigma_d: 0.00816                    # m/sqrt(m), distance noise without slip (thesis 3.3)
sigma_alpha: 0.02                   # rad/sqrt(rad), rotation noise per radian turned
sigma_alpha_floor: 0.00349066       # rad per increment
