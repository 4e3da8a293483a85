# Discrete drive command of the tracked Lurker robot: tracks and flippers are switched by relays.
Header header
int8 BACKWARD = -1
int8 STOP = 0
int8 FORWARD = 1
int8 left_track             # BACKWARD, STOP or FORWARD
int8 right_track            # BACKWARD, STOP or FORWARD
int8 front_flipper          # -1 = lower, 0 = hold, 1 = raise
int8 rear_flipper           # -1 = lower, 0 = hold, 1 = raise
