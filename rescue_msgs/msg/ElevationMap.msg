# A 2.5D elevation map: height and variance per grid cell (thesis 5.3).
Header header               # frame_id: frame of origin (map or odom_<agent>)
float32 resolution          # m per cell
uint32 width                # cells along x
uint32 height               # cells along y
geometry_msgs/Pose origin   # pose of cell (0,0)'s corner in header.frame_id
float32[] heights           # m, row-major (index = y * width + x); NaN = unknown
float32[] variances         # m^2, same layout; NaN = unknown
float32[] last_update       # distance travelled (m) by the robot when the cell was last updated, for variance growth (eq 5.15)
