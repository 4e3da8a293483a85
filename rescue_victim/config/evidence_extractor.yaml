# Parameters of the evidence_extractor nodelet (rescue_victim/EvidenceExtractor): evidence frames from the colour
# and thermal cameras (thesis 7.2, SPEC.md 6.2).
skin_y_min: 60                # skin class in YUV (OpenCV's BGR2YUV, 0..255): saturated skin tones, not grey floors
skin_y_max: 235
skin_u_min: 85
skin_u_max: 113              # skin tones reach 108, dusty brick 118
skin_v_min: 145
skin_v_max: 185
heat_min: 140                 # thermal grey level (0..255 = 10..50 deg C with the ThermalEye calibration): 30.4 deg C
heat_max: 255
min_blob_pixels: 20           # px, smallest skin or motion blob in the colour image
min_thermal_blob_pixels: 6    # px, smallest heat or motion blob in the thermal image
uniform_thermal_stddev: 1.0   # grey levels: a flatter thermal image carries no signal and is skipped
faces_on_thermal: false       # the visible-light cascade finds (almost) no faces in thermal images
motion_beta: 0.05             # running-average rate of the motion background
motion_threshold: 25.0        # grey levels of |background - image| that count as motion
motion_settle_frames: 3       # frames after the robot stopped before motion is reported
face_cascade: /usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml   # Debian opencv-data
face_scale_factor: 1.2        # image pyramid step of the cascade
face_min_neighbors: 3         # overlapping detections a face needs
face_min_size: 16             # px, smallest face
face_rotations: [0.0, 90.0, -90.0]   # deg: the image rotations searched (victims lie in any pose)
face_rotations_per_frame: 1   # rotations per image, cycling (each every third frame: 3x faster; 0 = all each time)
moving_speed: 0.01            # m/s: a faster pose change (tf) or twist and the camera moves (no motion evidence)
moving_turn_rate: 0.005       # rad/s: half a pixel between frames at 2 Hz; faster and every brick edge "moves"
max_pair_age: 0.25            # s between a colour image and its thermal partner
max_scan_age: 0.5             # s between an image and the scan that places its evidence
odom_topic: odom              # its twist, when the pose tracker fills it in
odom_frame: odom              # the pose change odom <- base_link between images gates motion too (our trackers
base_frame: base_link         # publish no twist); both prefixed with the agent's namespace
