# Parameters of the pdr nodelet (rescue_slam/Pdr). Defaults equal PdrOptions and StepDetectorOptions.
step_length: 0.7            # m, until calibrated
sigma_d2_per_m: 0.0025      # m^2 per m of step: (0.05 m)^2 d (thesis 3.5)
sigma_theta_deg: 15.0       # deg, heading standard deviation per step (thesis 3.5)
sample_rate: 100.0          # Hz, nominal IMU rate the low-pass is designed for
cutoff: 3.0                 # Hz, 4th-order Butterworth on the acceleration magnitude
min_step_interval: 0.3      # s
threshold_factor: 0.6       # standard deviations above the 2 s mean that a peak must reach
min_peak: 0.5               # m/s^2 above the mean, at least
window: 2.0                 # s, window of the mean, deviation and standing test
standing_variance: 0.15     # (m/s^2)^2, below it the wearer stands
imu_timeout: 0.5            # s of IMU silence reported as a gap
