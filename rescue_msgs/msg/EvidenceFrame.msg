# One region of victim evidence found in a camera image (thesis 7.2).
uint8 IR_HEAT = 0
uint8 IR_MOTION = 1
uint8 IR_FACE = 2
uint8 COLOR_SKIN = 3
uint8 COLOR_MOTION = 4
uint8 COLOR_FACE = 5
uint8 type
int32 u                     # px, left column of the bounding box in the source image
int32 v                     # px, top row
int32 w                     # px, width
int32 h                     # px, height
uint32 pixels               # px, number of evidence pixels inside the box
geometry_msgs/Point center  # m, 3D centre of the region in the camera frame (NaN if no range is known)
