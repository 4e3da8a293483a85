# Direction of a sound source (possible victim) relative to the robot.
Header header               # frame_id: microphone array frame
float32 bearing             # rad, counter-clockwise from the frame's x axis
float32 confidence          # [0, 1]
