# Parameters of the rescue_sim/Simulator nodelet. Defaults equal SimulatorNodeOptions; the scenario YAML holds the
# world, the agents and every sensor and noise parameter (doc/scenario_format.md).
scenario: ""                     # path of the scenario YAML (required; the launch files set it)
realtime_factor: 0.0             # sim s per wall s; 0 = as fast as possible, 1 = real time
publish_images: true             # colour and thermal camera images
publish_side_images: true        # the Lurker's side camera (camera_side/image_raw, for visual odometry)
publish_truth_tf: true           # tf map -> sim/<agent> (ground truth)
publish_start_transforms: true   # static map -> <agent>/odom at each start pose (known start; RFID-SLAM replaces it)
shutdown_when_finished: false    # end the process when the scenario's duration is reached
start_delay: 1.0                 # wall s between advertising and the first step, for subscribers to connect
markers_period: 1.0              # sim s between /sim/markers messages
seed: -1                         # >= 0 overrides the scenario's seed
duration: -1.0                   # > 0 overrides the scenario's duration (s)
truth_odom_agents: []            # agents whose <agent>/odom -> base_link tf comes from ground truth (those without a
                                 # pose tracker yet), so that their sensors can be placed; estimates never use it
