# One robot's part of a multi-robot plan over the topological RFID map (thesis 6.4).
string robot
string[] uids               # tag sequence; index = time step
float64 cost                # m, path length
