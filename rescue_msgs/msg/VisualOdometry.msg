# Motion class and distance from visual odometry of a tracked robot (thesis 3.4).
Header header
int8 BACKWARD = -1
int8 NONE = 0
int8 FORWARD = 1
int8 motion                 # classified motion of the ground under the side camera: BACKWARD, NONE or FORWARD
float32 vote_margin         # weighted votes of the winning class minus the runner-up, normalised to [0, 1]
float64 d                   # m, distance travelled in this frame (commanded speed x dt, signed by motion)
uint16 n_tracks             # KLT feature tracks that voted
