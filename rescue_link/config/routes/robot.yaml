# What crosses between a robot (Zerg, Lurker) and the command post, and how. {agent}: the robot.
routes:
  # To the command post: RFID-SLAM's edges (every one, in order), odometry for the corrected paths (2 Hz in order),
  # the victim detector's reports, the robot's state, its local grid (large: latest only, every 5 s, compressed).
  - {topic: "/{agent}/rfid/edges", type: rescue_msgs/RfidEdge, direction: out, mode: reliable}
  - {topic: "/{agent}/odom", type: nav_msgs/Odometry, direction: out, mode: reliable, max_rate: 2.0}
  - {topic: "/{agent}/victim/detections", type: rescue_msgs/VictimReport, direction: out, mode: reliable}
  - {topic: "/{agent}/mcu_state", type: rescue_msgs/McuState, direction: out, mode: latest, max_rate: 1.0}
  - {topic: "/{agent}/topo_graph", type: rescue_msgs/RfidGraph, direction: out, mode: latest, max_rate: 0.5}
  - {topic: "/{agent}/local_grid", type: nav_msgs/OccupancyGrid, direction: out, mode: latest, max_rate: 0.2, compress: true}
  # From the command post: the commander's high-level commands.
  - {topic: "/{agent}/high_level_command", type: rescue_msgs/HighLevelCommand, direction: in, mode: reliable}
  # The monitoring agent's GotoRfid action (rescue_explore, /<robot>/explore/goto_rfid) in actionlib's topic form:
  # goals and cancels come, status and feedback go as latest-only, the result goes in order.
  - {topic: "/{agent}/explore/goto_rfid/goal", type: rescue_msgs/GotoRfidActionGoal, direction: in, mode: reliable}
  - {topic: "/{agent}/explore/goto_rfid/cancel", type: actionlib_msgs/GoalID, direction: in, mode: reliable}
  - {topic: "/{agent}/explore/goto_rfid/status", type: actionlib_msgs/GoalStatusArray, direction: out, mode: latest, max_rate: 1.0}
  - {topic: "/{agent}/explore/goto_rfid/feedback", type: rescue_msgs/GotoRfidActionFeedback, direction: out, mode: latest, max_rate: 1.0}
  - {topic: "/{agent}/explore/goto_rfid/result", type: rescue_msgs/GotoRfidActionResult, direction: out, mode: reliable}
