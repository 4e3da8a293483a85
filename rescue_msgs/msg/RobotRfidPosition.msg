# The tag a robot is at, reported to the monitoring agent.
Header header
string robot
string uid
