# One RFID tag read by an agent's antenna, with the agent's pose estimate at the time of the read.
Header header               # stamp: time of the read; frame_id: the odom frame of the agent's pose estimate
string uid                  # tag UID as upper-case hex of the reader's UID (ISO 15693: 16 hex digits)
string agent                # agent id, e.g. "zerg1" or "responder2"
geometry_msgs/PoseWithCovariance pose   # agent base_link pose in header.frame_id at the read (m, rad)
float32 rssi                # dBm, NaN if the reader does not report it
bool self_deployed          # true if this agent dropped this tag itself
