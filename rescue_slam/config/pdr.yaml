# Parameters of the pdr nodelet (rescue_slam/Pdr). Defaults equal PdrOptions and StepDetectorOptions.
step_length: 0.7            # m, until calibrated
sigma_d2_per_m: 0.015       # m^2 per m of step: (0.122 m)^2 d, calibrated by NEES (bench/covariance_consistency); thesis 3.5: (0.05 m)^2 d
sigma_theta_deg: 15.0       # deg, heading standard deviation per step (thesis 3.5)
sample_rate: 100.0          # Hz, nominal IMU rate the low-pass is designed for
cutoff: 3.0                 # Hz, 4th-order Butterworth on the acceleration magnitude
min_step_interval: 0.3      # s
threshold_factor: 0.6       # standard deviations above the 2 s mean that a peak must reach
min_peak: 0.5               # m/s^2 above the mean, at least
window: 2.0                 # s, window of the mean, deviation and standing test
standing_variance: 0.15     # (m/s^2)^2, below it the wearer stands
imu_timeout: 0.5            # s of IMU silence reported as a gap
# The step heading through a gyro + compass filter (rescue_slam/heading_filter.h), as an AHRS: a compass jump the
# gyro does not see (a magnetic disturbance near steel) is rejected and the heading comes from the gyro through it.
heading_filter: true
compass_sigma_deg: 2.0              # deg, noise of one compass heading
gyro_noise_density: 0.001           # rad/sqrt(s), heading random walk from the gyro's noise
gyro_bias_random_walk: 0.0001       # rad/s/sqrt(s), drift of the gyro bias
heading_gate_sigmas: 4.0            # a heading this many innovation sigmas off the gyro's prediction is rejected
min_magnetic_disturbance: 0.1       # s of rejection before the compass counts as disturbed (diagnostics)
max_magnetic_disturbance: 120.0     # s, after this much rejection the compass is taken again
