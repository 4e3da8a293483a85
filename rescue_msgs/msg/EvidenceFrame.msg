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
geometry_msgs/Point center  # m, 3D centre of the region in the frame of the array's header (NaN if no range is known)
int32 u_color               # px, the box mapped into the colour image (thermal frames: through both cameras' rays)
int32 v_color
int32 w_color
int32 h_color
float32 width_m             # m, real-world width of the box at its range (0 if no range is known)
float32 height_m            # m, real-world height
float32 mean_value          # 0..255, mean of the source channel in the box (thermal: brightness rises with heat)
