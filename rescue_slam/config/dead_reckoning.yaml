# Parameters of the dead_reckoning nodelet (rescue_slam/DeadReckoning). Defaults equal DeadReckoningNodeOptions.
sigma_d: 0.00816              # m/sqrt(m): distance noise, variance |d| sigma_d^2 per increment (thesis 3.3, 0.816 cm/m)
sigma_alpha: 0.02             # rad/sqrt(rad): heading noise, variance |alpha| sigma_alpha^2 per increment
sigma_alpha_floor: 0.0005     # rad: heading noise added to every increment (0.03 deg; at 20 Hz about 1 deg per minute)
odom_frame: odom              # prefixed with the agent's namespace: zerg1/odom
base_frame: base_link         # prefixed with the agent's namespace: zerg1/base_link
publish_tf: true              # broadcast odom -> base_link
# tf_prefix: zerg1            # optional; defaults to the node's namespace
