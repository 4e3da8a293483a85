# Parameters of the joy nodelet (rescue_drivers/Joy): a joypad through the Linux joystick API.
device: /dev/input/js0   # the joystick device (the emulator makes a named pipe at a path of its choice)
autorepeat_rate: 20.0    # Hz: the last state again while nothing changes (0: only on change)
reconnect_min: 0.5       # s, first back-off after the pad is unplugged
reconnect_max: 4.0       # s
frame_id: joy
