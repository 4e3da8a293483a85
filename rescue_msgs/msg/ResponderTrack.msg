# The GPS/PDR track of a human responder, as received in a GPX <trk>.
Header header
string agent
sensor_msgs/NavSatFix[] points
