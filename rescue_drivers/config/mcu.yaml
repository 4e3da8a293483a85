# Parameters of the mcu nodelet (rescue_drivers/Mcu): the CardS12 microcontroller (doc/mcu_protocol.md).
port: /dev/ttyUSB2       # serial device (the emulator links a pseudo-terminal at a path of its choice)
baud: 115200             # RS-232 only
robot: zerg              # zerg | lurker: must match the MCU's IDENT
command_rate: 20.0       # Hz of drive commands; must be well above 1 / the MCU's watchdog (300 ms)
cmd_vel_timeout: 0.5     # s: an older cmd_vel or lurker_cmd counts as stop
track_width: 0.36        # m, effective skid-steer track (the Zerg's wheel base)
max_speed: 1.0           # m/s per side; faster commands are scaled down keeping the turn radius
data_timeout: 0.5        # s without a sensor frame before the MCU counts as gone and is reopened
release_timeout: 3.0     # s a deploy_tag call waits for the releaser
rearm_after_trip: true   # re-arm the motors, from rest, after a watchdog trip once commands get through again
time_sync_window: 100    # frames over which the least-delayed clock offset is taken
device_clock_is_ros_time: false  # true when the device counts ROS time itself (an emulator under
                                 # rescue_sim): stamps from its clock, no offset estimated
battery_low: 22.0        # V: diagnostics warn below (2 x 12 V lead batteries)
frame_id: base_link      # prefixed with the agent's namespace
# sensor_msgs/JointState on joint_states (robot_state_publisher): the URDF's joint names (rescue_description);
# "" = the robot has no such joint. Flippers only when the MCU reports them (the Lurker).
front_flipper_joint: front_flipper_joint
rear_flipper_joint: rear_flipper_joint
laser_tilt_joint: ""     # the Lurker's tilting laser: laser_tilt_joint (drivers.launch sets it for robot:=lurker)
reconnect_min: 0.5       # s, first back-off
reconnect_max: 8.0       # s
