# The simulator's demo (every agent on one ROS master, each agent's link through the radio gate): what an agent
# sends the command post. The command post's side (sim_station.yaml) publishes it under /link, so that the station
# hears the link's copies, not the agents' own topics on the shared master.
routes:
  - {topic: "/{agent}/rfid/edges", type: rescue_msgs/RfidEdge, direction: out, mode: reliable}
  - {topic: "/{agent}/odom", type: nav_msgs/Odometry, direction: out, mode: reliable, max_rate: 2.0}
  - {topic: "/{agent}/victim/detections", type: rescue_msgs/VictimReport, direction: out, mode: reliable}
