# Parameters of the RFID-SLAM station nodelet (rescue_slam/RfidSlamStation). Defaults equal RfidSlamGraphOptions
# and the nodelet's own.
# team_file: required, set by station.launch: a YAML file whose `agents` list ({name, type, start: [x, y, yaw]})
#   says who is out there and where each entered (m, m, rad in the map frame); type pedestrian uses the human
#   reader radius. A rescue_sim scenario is such a file (rescue_common/team.h).
# database: optional, set by station.launch: the command post's mission store (SQLite). The station writes every
#   accepted edge, each manual alignment, the odometry it keeps and the last solution there, and on start reloads
#   them and re-solves (a restart carries on where the station stopped). Unset: memory only.
detection_radius_robot: 0.20    # m, d_M of a robot's reader (thesis 4.3.5)
detection_radius_human: 0.30    # m, d_M of a responder's reader
loop_sigma_scale: 2.0           # loop edge position std = scale x d_M (thesis eq 4.46; SPEC A15)
loop_sigma_theta_robot: 3.0     # rad, heading std of a loop edge: a tag has no heading, so uninformative
loop_sigma_theta_human: 3.0     # rad  (SPEC A16's 10/15 deg pin the dead-reckoned heading error)
linear_initialization: true     # each optimisation starts from the linear solution (thesis eq 4.24)
optimizer: lm                   # lm: Levenberg-Marquardt (Gauss-Newton steps until one fails to decrease chi2,
                                # then damped), gn: plain Gauss-Newton
incremental_max_new_edges: 5    # at most this many new edges with loops: warm start from the last solution
map_frame: map
odom_frame: odom                # the agents' odometry frames are <agent>/odom
path_period: 2.0                # s between corrected-path updates when no edge arrives
tf_rate: 10.0                   # Hz of map -> <agent>/odom
publish_tf: true                # false for a second station beside the real one (the demo's perfect-link reference)
agent_topic_prefix: ""          # edges and odometry from <prefix>/<agent>/rfid/edges, .../odom ("": the agents' own
                                # topics; the one-master demo hears the team link's copies under /link)
graph_period: 0.5               # s (wall), at most one graph / marker publication per period (the last within one)
edge_queue: 10000               # messages per agent's edge subscription (a link's backlog arrives as a burst)
settle_after: 2.0               # s (wall) without an edge, then one full solve from the linear solution (0: never):
                                # the graph then depends on the edges alone, not on how a link delayed them
