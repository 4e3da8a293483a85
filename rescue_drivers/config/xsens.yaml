# Parameters of the xsens nodelet (rescue_drivers/Xsens): an MTi/MTx/MTi-600 on Xbus (MTData2 or legacy MTData).
port: /dev/ttyUSB1        # serial device (the emulator links a pseudo-terminal at a path of its choice)
baud: 115200
message_format: mtdata2   # mtdata2 (MTi-1/600 series) | mtdata_quaternion, mtdata_euler (legacy MTi/MTx, the thesis's)
rate: 100                 # Hz of orientation, acceleration, rate of turn and magnetic field
filter_profile: 0         # device scenario / filter profile id to set (0: leave the device's); choose the one with
                          # magnetic-disturbance adaptation (AMD) indoors, per the device's documentation
data_timeout: 0.5         # s without a sample before the device counts as gone and is reopened
reconnect_min: 0.5        # s, first back-off
reconnect_max: 8.0        # s
sigma_roll_pitch_deg: 0.5 # datasheet accuracy, into the orientation covariance
sigma_yaw_deg: 1.0
time_sync_window: 100     # samples over which the least-delayed offset of the sample time (10 kHz) is taken
device_clock_is_ros_time: false  # true when the device counts ROS time itself (an emulator under rescue_sim)
frame_id: imu             # prefixed with the agent's namespace
