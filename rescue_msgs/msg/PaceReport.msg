# How far a node has processed one of its inputs, for a simulator that paces itself by its consumers (rescue_sim's
# ~pace): the simulator does not run ahead of what it sent on that input by more than the lead. Sent on /sim/pace
# only while a pacing simulator listens (rescue_common/ros_pace.h).
Header header       # stamp: the newest input message fully processed (its own stamp, ROS time = sim time)
string node         # the reporting node's name (e.g. /zerg1/scan_matcher)
string topic        # the input topic, resolved (e.g. /zerg1/scan)
float64 max_lead    # s the simulator may run ahead of this input; 0: lock-step (each message handled before the
                    # next step); negative: the simulator's own ~pace_max_lead
