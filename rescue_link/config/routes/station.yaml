# The command post's side: the mirror of robot.yaml / responder.yaml for every peer ({peer}).
routes:
  - {topic: "/{peer}/rfid/edges", type: rescue_msgs/RfidEdge, direction: in, peers: "{peers}", latch: false}
  - {topic: "/{peer}/odom", type: nav_msgs/Odometry, direction: in, peers: "{peers}"}
  - {topic: "/{peer}/victim/detections", type: rescue_msgs/VictimReport, direction: in, peers: "{peers}"}
  - {topic: "/{peer}/mcu_state", type: rescue_msgs/McuState, direction: in, peers: "{peers}", latch: true}
  - {topic: "/{peer}/topo_graph", type: rescue_msgs/RfidGraph, direction: in, peers: "{peers}", latch: true}
  - {topic: "/{peer}/local_grid", type: nav_msgs/OccupancyGrid, direction: in, peers: "{peers}", latch: true}
  - {topic: "/{peer}/high_level_command", type: rescue_msgs/HighLevelCommand, direction: out, peers: "{peers}"}
