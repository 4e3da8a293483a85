# Parameters of the elevation_mapper nodelet (rescue_mapping/ElevationMapper); thesis 5.3, SPEC 4.3.
cell_size: 0.05                  # m
cells: 300                       # cells per side: a 15 m square rolling with the robot
gate_c: 1.0                      # Mahalanobis gate of the cell update (thesis)
gate_with_observation_variance: false   # gate on sqrt(var_cell + var_obs) instead of sqrt(var_cell)
sigma_range: 0.01                # m, laser range noise (URG +-10 mm)
sigma_tilt_deg: 0.5              # deg, vibration of the laser's pitch
variance_per_meter: 0.00225      # m^2 per m travelled since a cell's update (eq 5.15)
variance_per_radian: 0.0025      # m^2 per rad turned since a cell's update
range_min: 0.02                  # m
range_max: 4.0                   # m
sigma_pitch_deg: 3.0             # deg, IMU pitch noise of the 3D tracker (covers biases of a few degrees)
sigma_yaw_deg: 1.0               # deg
sigma_distance_per_meter: 0.05   # m/m
height_correction: true          # fuse the ground under the robot into its height (eq 5.10)
correction_gate: 5.0             # sigmas
ground_max_spread: 0.03          # m: no correction on an edge (3x3 cells spanning more)
recenter_margin: 4.5             # m from the border at which the map rolls
publish_period: 1.0              # s between elevation_map / elevation_cloud messages (with incremental smoothing)
global_period: 5.0               # s between merges of the global map (0: never)
max_scan_age: 0.5                # s: a scan further than this from the nearest odometry is skipped
max_wait: 1.0                    # s: a scan waits at most this long for the odometry and attitude of its time
odom_frame: odom                 # prefixed with the agent's namespace
base_frame: base_link
map_frame: /map
# corrected_path_topic: /station/<agent>/corrected_path   (default)
image_prefix: ""                 # PNGs <prefix>_height.png, _height_smoothed.png, _sigma.png, _global_height.png
image_period: 0.0                # s between image writes (0: at shutdown only)
image_height_min: -0.05          # m, colour scale of the height images
image_height_max: 0.40
