# Tags known near a robot, with their positions in the robot frame (local exploration, thesis 6.2.2).
Header header               # frame_id: base_link of the robot
string[] uids
geometry_msgs/Point[] positions   # m, one per uid
