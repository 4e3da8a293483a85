# The command post's side of sim_agent.yaml: every peer's messages published under /link/<peer>/... (the station and
# the victim registry take agent_topic_prefix: /link).
routes:
  - {topic: "/{peer}/rfid/edges", type: rescue_msgs/RfidEdge, direction: in, peers: "{peers}", local: "/link/{peer}/rfid/edges"}
  - {topic: "/{peer}/odom", type: nav_msgs/Odometry, direction: in, peers: "{peers}", local: "/link/{peer}/odom"}
  - {topic: "/{peer}/victim/detections", type: rescue_msgs/VictimReport, direction: in, peers: "{peers}", local: "/link/{peer}/victim/detections"}
