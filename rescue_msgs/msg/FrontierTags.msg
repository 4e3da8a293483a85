# A robot's report on the tags near it for the monitoring agent's frontier set U (thesis 6.4.3): whether each still
# borders unexplored space on the robot's local grid.
Header header
string robot
string[] uids
bool[] frontier             # one per uid: true if a frontier not yet visited lies within frontier_radius of the tag
bool exhausted              # true if the robot found no frontier left on its local grid (returning or done)
