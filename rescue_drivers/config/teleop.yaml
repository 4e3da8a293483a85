# Parameters of the teleop nodelet (rescue_drivers/Teleop): joypad to cmd_vel (and the Lurker's relays).
deadman_button: 4        # must be held to drive
axis_linear: 1           # stick axis for forward/backward
axis_angular: 0          # stick axis for turning
scale_linear: 0.5        # m/s at full deflection
scale_angular: 1.0       # rad/s at full deflection
deadzone: 0.1            # |axis| below is 0; the range above is rescaled to start at 0
flipper_front_up: 3
flipper_front_down: 0
flipper_rear_up: 2
flipper_rear_down: 1
track_threshold: 0.3     # Lurker: a track relay runs when its mixed command passes this
lurker: false            # also publish rescue_msgs/LurkerCommand on lurker_cmd (what the MCU driver and the simulator take)
joy_timeout: 0.5         # s without Joy while driving before one stop command
