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
