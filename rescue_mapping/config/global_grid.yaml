# Parameters of the global_grid nodelet (rescue_mapping/GlobalGrid, at the station); SPEC 4.4.
resolution: 0.05          # m per cell
p_occupied: 0.8
p_free: 0.2
render_period: 10.0       # s between renders from the corrected trajectories
keyframe_distance: 0.3    # m a robot moves before its next scan is kept
keyframe_angle: 0.2       # rad
max_range: 5.6            # m; readings beyond count as no return
save_prefix: ""           # writes <prefix>.pgm, .yaml (map_server) and .png at each render
map_frame: map
path_namespace: /station  # corrected paths on <path_namespace>/<robot>/corrected_path
# robots: [zerg1, zerg2, lurker1]   the robots whose scans are mapped; unset: the robots of team_file
# team_file: a team file (rescue_common/team.h; a rescue_sim scenario is one); station.launch sets it
# Laser loop closure (rescue_slam LaserLoopCloser): the keyframes become a pose graph (path edges from each robot's
# odometry between them, the corrected paths as priors every 5 m of travel); loops between keyframes near each other
# (of any robots) are verified by a scan-to-submap match; the grid is rendered from the result, and also without it
# (<prefix>_without_loops.*) for comparison.
loop_closure: true
loop_closure_period: 60.0     # s between loop-closure runs (in their own thread, at low priority)
# The path edges' covariance: how much the robot's own odometry covariance (/<robot>/odom, nav_msgs/Odometry) grew
# between the two keyframes (a Zerg's scan matcher with absolute heading: ~0.02 m/sqrt(m) and almost no heading
# drift; the Lurker's visual odometry: ~0.13 m/sqrt(m), 0.05 rad/sqrt(m)); false, or no odometry message within
# 0.5 s of a keyframe: the model below, one for every robot.
loop_odometry_covariance: true
loop_sigma_d: 0.05            # m/sqrt(m): odometry between keyframes (the path edges)
loop_sigma_theta: 0.02        # rad/sqrt(m)
# The corrected paths as priors (one every 5 m of travel): their position sigma is the robot's odometry's at that
# keyframe (RFID-SLAM's path is about as sure as the odometry it corrects), within [min, max]; max without it.
loop_prior_sigma_xy: 1.0      # m (max)
loop_prior_min_sigma_xy: 0.05 # m
loop_prior_sigma_theta: 0.1   # rad
loop_candidate_radius: 5.0    # m between keyframe estimates for a loop candidate
loop_search_xy: 2.0           # m, half-width of the match's search window
loop_min_score: 0.6           # mean likelihood-field value (0..1) for a loop edge
