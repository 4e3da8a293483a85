# Parameters of the sensor_relay nodelet (rescue_slam/SensorRelay): a generic robot's sensors on the stack's topics,
# frames under the agent's prefix (scan_in -> scan always).
imu: false                          # relay imu_in -> imu/data
rfid: false                         # relay rfid_in -> rfid/detections
default_frame_scan: laser           # frame of a scan that has none
default_frame_imu: imu              # frame of an IMU sample that has none
default_frame_rfid: rfid_antenna    # frame of a tag read that has none
