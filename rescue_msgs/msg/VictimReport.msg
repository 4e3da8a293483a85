# A victim hypothesis, as detected by the MRF detector and reviewed by the operator.
uint8 PENDING = 0           # detected, not yet reviewed
uint8 CONFIRMED = 1         # an operator confirmed it
uint8 DISCARDED = 2         # an operator rejected it (false alarm)
Header header
uint32 id                   # unique per detecting agent (detector), or per registry (registry's victims)
string agent                # detecting agent (the registry: the first that found it)
geometry_msgs/PointStamped position   # m, the victim's centre as estimated by the robot: frame <agent>/odom (detector)
                                      # or map (registry: the robot's estimate at detection, before later correction)
float32 confidence          # posterior probability of a victim, [0, 1]
uint8 state                 # PENDING, CONFIRMED or DISCARDED
EvidenceFrame[] evidence    # the evidence that supported the detection
sensor_msgs/Image color     # crop of the colour camera around the evidence (empty if none)
sensor_msgs/Image thermal   # crop of the thermal camera around the evidence (empty if none)
string note                 # free text by the operator
# Attachment to the RFID graph (thesis 4: victims move with the corrected graph).
string tag_uid              # the tag the detecting robot read last before the detection ("" if none yet)
geometry_msgs/Vector3 tag_offset      # m, victim minus the robot's position at that read, in <agent>/odom axes
geometry_msgs/PointStamped corrected  # m, map: tag's corrected position plus the offset (registry; NaN if no tag)
uint32 detections           # detections merged into this victim (registry) or frames behind it (detector)
string[] agents             # every agent that detected it (registry)
# Attachment to the corrected trajectory: the victim in the robot's frame at the detection, so that the registry
# places it along the trajectory RFID-SLAM corrects (position and heading), not only by the last tag's shift.
geometry_msgs/Pose2D robot_pose       # m, rad: the detecting robot's base in <agent>/odom at header.stamp (NaN: unknown)
