# Parameters of the topo_map nodelet (rescue_explore/TopoMap): one robot's topological map (thesis 6.3, SPEC.md 5.4).
sigma_base: 0.05          # m, standard deviation of an edge's displacement at zero length
sigma_per_sqrt_m: 0.05    # m/sqrt(m): the displacement's variance grows by its square per metre driven
odom_heading: 0.0         # rad, heading of the odom x axis in the map when no team_file gives the start
publish_period: 1.0       # s between topo_graph, robot_rfid_position and markers
teammates: []             # agents whose topo_graph is merged in (/<name>/topo_graph)
radio_links_topic: ""     # rescue_msgs/RadioLinks: merge a teammate's map only while linked ("" : whenever it arrives)
odom_frame: odom
base_frame: base_link
# team_file: a team file (a rescue_sim scenario is one) whose entry for this agent gives its start heading
