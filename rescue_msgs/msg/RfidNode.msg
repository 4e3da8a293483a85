# A vertex of the RFID graph.
uint8 RFID = 0              # a tag
uint8 START = 1             # the start pose of an agent (anchors its first edge)
uint8 VICTIM = 2            # a victim location attached to the graph
string uid                  # tag UID, or "start/<agent>", or "victim/<id>"
uint8 type                  # RFID, START or VICTIM
geometry_msgs/Pose2D pose   # pose in the map frame: x, y in m, theta in rad
float64[9] covariance       # 3x3 row-major marginal covariance of (x, y, theta): m^2, m*rad, rad^2
