# Where an agent is relative to the tag it read last, exchanged over radio: a teammate that knows the same tag in
# its own map places the agent in its own frame without a shared map frame (thesis 6.2.2, SPEC.md [A25]).
Header header
string robot
string uid                  # the last tag the robot read
geometry_msgs/Vector3 displacement   # m, the robot's position now minus its position at that read, north-aligned axes (z = 0)
