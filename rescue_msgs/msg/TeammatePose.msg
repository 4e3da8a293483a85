# A teammate's pose expressed in my frame, exchanged over radio (thesis 6.2.2).
Header header
string robot                # teammate
geometry_msgs/Pose2D pose_in_my_frame   # m, rad
geometry_msgs/Vector3 displacement      # m, teammate's displacement since its last message
