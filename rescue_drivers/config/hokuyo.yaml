# Parameters of the hokuyo nodelet (rescue_drivers/Hokuyo): a URG-04LX on SCIP 2.0.
port: /dev/ttyACM0       # serial or USB-ACM device (the emulator links a pseudo-terminal at a path of its choice)
baud: 115200             # RS-232 only; USB-ACM ignores it
scan_mode: continuous    # continuous (MD stream) | polled (a GD scan at poll_rate, e.g. per tilt position)
poll_rate: 10.0          # Hz, polled mode only
cluster: 1               # steps per reading (1: 683 readings over 240 deg)
frame_id: laser          # prefixed with the agent's namespace
scan_timeout: 1.0        # s without a scan before the device counts as gone and is reopened
reconnect_min: 0.5       # s, first back-off
reconnect_max: 8.0       # s, back-off doubles up to this
time_sync_window: 100    # scans over which the least-delayed clock offset is taken
device_clock_is_ros_time: false  # true when the device counts ROS time itself (an emulator under
                                 # rescue_sim): stamps from its clock, no offset estimated
