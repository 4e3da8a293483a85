# An operator's command from IncidentCommander to a robot executive.
uint8 GOTO_POSE = 0
uint8 BEHAVIOR = 1
uint8 STOP = 2
Header header
string robot
uint8 type
geometry_msgs/PoseStamped target   # goal pose when type == GOTO_POSE
string behavior             # behaviour name when type == BEHAVIOR, e.g. "climb_stairs"
