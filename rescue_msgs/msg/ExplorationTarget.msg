# A target for exploration: a frontier, a tag, or a pose given by the operator.
uint8 FRONTIER = 0
uint8 RFID = 1
uint8 OPERATOR = 2
Header header               # frame_id of pose
string robot                # robot assigned to it ("" if unassigned)
uint8 type                  # FRONTIER, RFID or OPERATOR
string uid                  # tag UID when type == RFID
geometry_msgs/Pose pose     # m, rad
float32 utility             # unitless utility of the target (higher is better)
