# The command post's side: the mirror of robot.yaml / responder.yaml for every peer ({peer}).
routes:
  - {topic: "/{peer}/rfid/edges", type: rescue_msgs/RfidEdge, direction: in, peers: "{peers}", latch: false}
  - {topic: "/{peer}/odom", type: nav_msgs/Odometry, direction: in, peers: "{peers}"}
  - {topic: "/{peer}/victim/detections", type: rescue_msgs/VictimReport, direction: in, peers: "{peers}"}
  - {topic: "/{peer}/mcu_state", type: rescue_msgs/McuState, direction: in, peers: "{peers}", latch: true}
  - {topic: "/{peer}/topo_graph", type: rescue_msgs/RfidGraph, direction: in, peers: "{peers}", latch: true}
  - {topic: "/{peer}/local_grid", type: nav_msgs/OccupancyGrid, direction: in, peers: "{peers}", latch: true}
  - {topic: "/{peer}/high_level_command", type: rescue_msgs/HighLevelCommand, direction: out, peers: "{peers}"}
  - {topic: "/{peer}/explore/goto_rfid/goal", type: rescue_msgs/GotoRfidActionGoal, direction: out, peers: "{peers}"}
  - {topic: "/{peer}/explore/goto_rfid/cancel", type: actionlib_msgs/GoalID, direction: out, peers: "{peers}"}
  - {topic: "/{peer}/explore/goto_rfid/status", type: actionlib_msgs/GoalStatusArray, direction: in, peers: "{peers}", mode: latest}
  - {topic: "/{peer}/explore/goto_rfid/feedback", type: rescue_msgs/GotoRfidActionFeedback, direction: in, peers: "{peers}", mode: latest}
  - {topic: "/{peer}/explore/goto_rfid/result", type: rescue_msgs/GotoRfidActionResult, direction: in, peers: "{peers}"}
