# Parameters of the local_explorer nodelet (rescue_explore/LocalExplorer); thesis 6.2, SPEC.md 5.1-5.3.
# Local navigation: A* on local_costmap, step cost d (1 + alpha_occ occ) (eq 6.1)
occ_block: 0.65           # cells at or above this occupancy are not entered
alpha_occ: 5.0            # weight of the occupancy in the step cost
unknown_occupancy: 0.5    # occupancy taken for never-observed cells
teammate_cost: 10.0       # m per step added within teammate_radius of a teammate
teammate_radius: 0.6      # m
max_expansions: 200000    # cells expanded at most per A* search
# Frontiers and their utility U = gamma1 F_a - gamma2 F_v (eqs 6.2-6.4)
free_threshold: 0.5       # observed cells below this (inflated) occupancy are free: a narrow corridor
                          # stays above 0.3 in the planning copy
min_cluster_cells: 3      # smaller frontier clusters are noise
max_cluster_cells: 25     # longer frontiers are split into pieces of at most this many cells
border_is_frontier: true  # the free border of the rolling grid is a frontier (the unknown lies beyond)
gamma1: 1.0               # weight of the heading term (inertia)
gamma2: 0.5               # weight of the visits remembered by the tags
min_distance: 0.1         # m, floor of the distance in F_v
# Path following
max_speed: 0.3            # m/s
max_turn_rate: 0.8        # rad/s
lookahead: 0.35           # m along the path
turn_in_place: 0.7        # rad of heading error above which the robot turns on the spot
goal_tolerance: 0.15      # m
blocked_occupancy: 0.65   # a path cell this occupied ahead stops the robot
check_distance: 0.4       # m of path ahead checked for obstacles
stuck_time: 4.0           # s without progress while commanded: wedged
stuck_progress: 0.05      # m
backout_time: 1.5         # s of backing out when wedged
backout_speed: 0.1        # m/s
# Visited-pose memory written into the tags (bytes 180..255, rescue_common/tag_layout.h)
memory_resolution: 0.5    # m per memory cell
memory_radius: 4.0        # m around a tag
# Tag deployment
tag_spacing: 1.0          # m: release when no known tag lies closer (thesis)
narrow_width: 1.2         # m: a passage narrower than this is narrow
narrow_spacing: 0.6       # m: in a narrow passage, release when no tag lies closer
width_occupied_threshold: 0.65  # occupancy of an obstacle for the free width
width_max_probe: 3.0      # m searched to each side for the free width
# The explorer
target_period: 1.0        # s between frontier choices (thesis: 1 Hz)
commitment: 0.3           # utility added to the frontier at the current target (no turning back and forth)
replan_period: 0.2        # s between A* re-plans (thesis: 5 Hz)
trail_spacing: 0.25       # m between recorded poses of the robot's trail
trail_seen_radius: 1.0    # m: a frontier this close to the robot's older trail was seen already
trail_recent: 3.0         # m of the latest trail not counted as older
done_after: 10.0          # s without a reachable frontier before the robot counts itself done and returns
home_tolerance: 0.3       # m from the start at which the return ends
revisit_distance: 1.5     # m the robot must have left a tag before a read is a new visit
odom_heading: 0.0         # rad, heading of the odom x axis in the map when no team_file gives the start
deploy_period: 0.5        # s between deployment decisions
give_way_distance: 0.8    # m: a higher-priority teammate this close ahead stops the robot (when teammates are known)
global_goal_tolerance: 0.5  # m from a GotoRfid tag at which the step is accomplished
priority_shuffle_time: 10.0  # s of giving way after which the robot takes precedence (thesis: shuffle after 10 s)
precedence_time: 10.0     # s the robot then ignores the give-way rule (teammate costs still apply)
safety_distance: 0.5      # m: never a motion toward any teammate closer than this, whatever the priorities
# The node
control_period: 0.1       # s (ROS time) between control steps
marker_period: 0.5        # s between markers and state diagnostics
odom_frame: odom
base_frame: base_link
tag_memory: true          # read and write the pose-memory section of visited tags
deploy: true              # release tags through deploy_tag by the deployment policy
deploy_verify_time: 2.0   # s for a released tag's UID to be read back
max_pose_age: 0.5         # s: an older pose (tf) stops the robot
# Global tasks (GotoRfid action explore/goto_rfid) and the frontier-tag reports (explore/frontier_tags, 1 Hz)
goto_fail_time: 10.0      # s without a path to the tag before the step fails (FAILURE)
operator_yield_time: 0.5  # s off the drive topic after a command on it from another node (RoboGui, a joypad)
frontier_radius: 2.0      # m: a tag with an unvisited frontier this close is a frontier tag
frontier_report_distance: 1.5  # m: the LRS tags this close to the robot are reported
drive: cmd_vel            # cmd_vel (Twist: the Zerg's MCU) | lurker_cmd (track relays: the Lurker's MCU)
spin_rate: 0.4            # rad/s: with lurker_cmd, turn rates at least this high spin the Lurker on the spot
teammate_timeout: 3.0     # s: a teammate pose (teammates, from topo_map through a shared tag) older than this is forgotten
# team_file: a team file (a rescue_sim scenario is one) whose entry for this agent gives its start heading
