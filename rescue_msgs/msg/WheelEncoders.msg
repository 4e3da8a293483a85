# Raw and derived state of a 4-wheel skid-steer base (Zerg), one sample of all four encoders.
# Wheel order in every array: 0 = left front (LF), 1 = right front (RF), 2 = left rear (LR), 3 = right rear (RR).
# Producer: MCU driver or simulator. Consumer: slip_odometry.
Header header              # stamp: time the MCU latched the counters; frame_id: base_link of the agent
int32[4] ticks             # cumulative encoder counts (wrap at int32), ticks
time[4] wheel_stamps       # time each counter was latched (equal to header.stamp on the CardS12)
float64[4] velocity        # wheel surface speed over the last MCU period, m/s, positive = forward
float64 ticks_per_meter    # encoder resolution at the wheel surface, ticks/m
