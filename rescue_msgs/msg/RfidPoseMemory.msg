# Exploration memory stored on a tag: which directions around it were already explored (thesis 6.2.2).
string uid                  # tag UID
float32 resolution          # m per cell of the offsets below
int8[] dx                   # cell offsets of visited cells, relative to the tag, in the map frame's axes
int8[] dy
uint8[] count               # number of visits of each cell
