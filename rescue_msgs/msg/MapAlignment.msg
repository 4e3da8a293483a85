# Alignment of a robot's map to the command post's map.
Header header
string robot
geometry_msgs/Pose2D map_from_robot   # pose of the robot's map frame in the common map frame: m, rad
bool manual                 # true if the operator set it by hand
