# Housekeeping of the robot's microcontroller (CardS12): power, flippers, touch sensors, watchdog.
Header header
float32 battery_voltage        # V
float32 front_flipper_angle    # rad, 0 = flipper level with the tracks, positive = tip raised (Lurker only, NaN if absent)
float32 rear_flipper_angle     # rad, same convention (Lurker only, NaN if absent)
uint16[4] touch_bits           # 10 touch sensors per flipper, bit i = sensor i pressed (front-left, front-right, rear-left, rear-right)
float32 laser_tilt_angle       # rad, servo angle of the tilting laser, positive = pitched down
uint8 tags_remaining           # RFID tags left in the releaser
bool motors_enabled            # false while the MCU holds the motors (e-stop or watchdog)
bool watchdog_tripped          # true when the MCU stopped the motors because commands stopped arriving
uint32 frames_dropped          # cumulative count of frames rejected by the driver (bad CRC, truncated)
