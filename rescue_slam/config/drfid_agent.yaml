# Parameters of the drfid_agent nodelet (rescue_slam/DrfidAgent).
tag_memory_bytes: 180    # bytes 0..179 of a 256-byte tag (rescue_common/tag_layout.h): 6 entries of 27 bytes after
                         # the 16-byte header; bytes 180..255 hold the explorers' pose memory
give_up_after: 3.0        # s after its read before an edge whose tag could not be written is given up
radio_exchange: true     # exchange entries with agents in radio range (union by key, as through a tag)
exchange_period: 2.0     # s between broadcasts of the agent's entries (sent only when it learned something)
exchange_topic: /drfid/exchange   # shared by all agents
radio_links_topic: ""     # rescue_msgs/RadioLinks: who is connected to whom (the mesh radio's link report; the
                          # launch files pass /sim/radio in the simulator); empty: entries accepted from every agent
start_pose: [0.0, 0.0, 0.0]   # the agent's start in the map (x m, y m, yaw rad) when no team file is given
# team_file: a team file (a rescue_sim scenario is one) whose entry for this agent gives its start; the launch
#   files set it from their agents_file argument
north_aligned: true           # write edges in map axes (heading from start_pose and the agent's own odometry), so
                              # agents' edges join at shared tags; needed for the local correction
tag_memory: true              # read and write the tags' memory; false: own edges go straight into the graph
                              # and only the radio shares them (the radio test; tags that must not be written)
map_frame: map                # frame of drfid/corrected_graph
