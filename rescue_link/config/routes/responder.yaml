# What crosses between a responder's body-worn computer (PDR, RFID reader) and the command post.
routes:
  - {topic: "/{agent}/rfid/edges", type: rescue_msgs/RfidEdge, direction: out, mode: reliable}
  - {topic: "/{agent}/odom", type: nav_msgs/Odometry, direction: out, mode: reliable, max_rate: 2.0}
  - {topic: "/{agent}/victim/detections", type: rescue_msgs/VictimReport, direction: out, mode: reliable}
