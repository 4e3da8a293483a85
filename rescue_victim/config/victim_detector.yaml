# Parameters of the victim_detector nodelet (rescue_victim/VictimDetector): the MRF detector (thesis 7.3).
model_file: ""            # the MRF model; the launch files pass $(find rescue_victim)/config/victim_model.yaml
solver: mincut            # MAP by mincut (exact for the associative binary model) | lp (GLPK's simplex)
min_confidence: 0.5       # a detection needs a victim frame at least this confident
cluster_distance: 0.6     # m between victim frames of one detection
min_cluster_frames: 2     # victim frames a detection needs (one alone is too often a Haar hit on a brick wall)
track_distance: 1.0       # m: a detection this close to a track updates it
report_period: 2.0        # s between reports of one track
crop_margin: 8            # px around the evidence in the crops
odom_frame: odom          # prefixed with the agent's namespace
base_frame: base_link     # the robot's pose in odom at each report (prefixed too): the registry corrects along it
