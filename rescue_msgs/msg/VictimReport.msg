# A victim hypothesis, as detected by the MRF detector and reviewed by the operator.
uint8 PENDING = 0           # detected, not yet reviewed
uint8 CONFIRMED = 1         # an operator confirmed it
uint8 DISCARDED = 2         # an operator rejected it (false alarm)
Header header
uint32 id                   # unique per detecting agent
string agent                # detecting agent
geometry_msgs/PointStamped position   # m, in map (or odom_<agent> before correction)
float32 confidence          # posterior probability of a victim, [0, 1]
uint8 state                 # PENDING, CONFIRMED or DISCARDED
EvidenceFrame[] evidence    # the evidence that supported the detection
sensor_msgs/Image color     # snapshot of the colour camera at detection (empty if none)
sensor_msgs/Image thermal   # snapshot of the thermal camera at detection (empty if none)
string note                 # free text by the operator
