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
device_agents: []                # agents whose devices are emulated (rescue_drivers): their device topics, cmd_vel,
                                 # lurker_cmd and tag services move under /<agent>/device/
# Pacing by the consumers (the demo turns it on): the nodes that report on /sim/pace (rescue_common/ros_pace.h) -
# the pose trackers, the elevation mapper, the RFID edge estimators and DRFID agents - keep the simulator from
# running more than a lead ahead of their inputs, so that a loaded machine changes the speed, not the results.
pace: false
pace_max_lead: 0.3               # sim s a consumer may lag behind what was sent to it (unless it asks for less)
pace_timeout: 2.0                # wall s a consumer may hold the simulator; then not waited for until it moves on
first_wait: 10.0                 # wall s at most before the first step, waiting for the nodes in wait_for
wait_for: []                     # node names (as they report on /sim/pace) to hear from before the first step
wait_for_subscribers: []         # simulator topics (full names) that need a subscriber before the first step, e.g.
                                 # a recorder's /sim/<agent>/ground_truth (waited for first_wait at most, pace or not)
