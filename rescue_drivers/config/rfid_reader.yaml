# Parameters of the rfid_reader nodelet (rescue_drivers/RfidReader): an ISO 15693 reader on our serial framing.
port: /dev/ttyUSB0       # serial device (the emulator links a pseudo-terminal at a path of its choice)
baud: 115200
inventory_rate: 10.0     # Hz, antenna field polls
reply_timeout: 0.2       # s to wait for a reply before retrying
retries: 2               # retries of a command without a (valid) reply
service_timeout: 2.0     # s a rfid/read or rfid/write call waits for the reader
memory_bytes: 256        # user memory per tag (Tagsys Ario: 2048 bit)
reconnect_min: 0.5       # s, first back-off
reconnect_max: 8.0       # s
odom_frame: odom         # the detections carry the pose odom -> base_link (prefixed with the agent)
base_frame: base_link
