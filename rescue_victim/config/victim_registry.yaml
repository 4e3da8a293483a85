# Parameters of the victim_registry nodelet (rescue_victim/VictimRegistry) at the station.
merge_distance: 1.0       # m: a detection this close to a victim (after correction) is that victim
agents: []                # robots whose /<agent>/victim/detections are collected
database: ""              # SQLite file ("": memory only); station.launch passes one
agent_topic_prefix: ""    # detections from <prefix>/<agent>/victim/detections ("": the agents' own topics; the
                          # one-master demo hears the team link's copies under /link)
graph_topic: rfid_graph   # RFID-SLAM's corrected graph (rescue_msgs/RfidGraph): tag attachment until a path covers
corrected_path_topic: corrected_path  # RFID-SLAM's corrected trajectory per agent, "<agent>/<this>" (nav_msgs/Path)
trajectory_tolerance: 0.5 # s: a corrected path covers a detection up to this far past its ends
map_frame: map
publish_period: 1.0       # s between victim lists and markers
team_file: ""             # agents' starts (a scenario file is one): odom positions into the map by odometry alone
                          # ("before RFID-SLAM"); empty or an agent not in it: tf <agent>/odom -> map
