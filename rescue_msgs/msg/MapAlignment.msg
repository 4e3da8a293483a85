# Alignment of a robot's map to the command post's map.
Header header
string robot
geometry_msgs/Pose2D map_from_robot   # m, rad: pose of the robot's map (its odometry's origin, i.e. its entry pose) in the common map frame
bool manual                 # true if the operator set it by hand
