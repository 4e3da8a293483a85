# Parameters of the monitoring_agent nodelet (rescue_explore/MonitoringAgent) at the station (thesis 6.4.3,
# SPEC.md 5.5-5.6).
solver: sequential_ga     # greedy | assignment_ga | sequential_ga
ga_time_limit: 1.0        # s of wall time per plan (thesis)
ga_population: 10
detect_swaps: true        # head-on edge swaps count as conflicts ([A28])
period: 30.0              # s between evaluations of the robots' hop distance to the frontier tags
hop_threshold: 5          # hops: a robot farther than this from every frontier tag is sent out
lost_timeout: 60.0        # s without a report before a robot is dropped
step_timeout: 60.0        # s for one step of a plan before the robot goes back to local exploration
default_length: 1.0       # m, length of a traversal no topological map holds (the tag spacing)
robots: []                # the robots it coordinates (namespaces)
update_period: 0.5        # s between the agent's checks (and the next step after an ACCOMPLISHED)
radio_links_topic: ""     # rescue_msgs/RadioLinks: no orders to a robot without a link to "station" ("" : all reachable)
