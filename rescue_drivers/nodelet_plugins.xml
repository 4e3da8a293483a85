<library path="lib/librescue_drivers_nodelets">
  <class name="rescue_drivers/Hokuyo" type="rescue_drivers::HokuyoNodelet" base_class_type="nodelet::Nodelet">
    <description>Hokuyo URG-04LX over SCIP 2.0: checked replies, continuous MD scans as sensor_msgs/LaserScan with the device's angles and synchronised stamps, reconnection with back-off.</description>
  </class>
  <class name="rescue_drivers/RfidReader" type="rescue_drivers::RfidReaderNodelet" base_class_type="nodelet::Nodelet">
    <description>ISO 15693 RFID reader: inventory as rescue_msgs/RfidDetection, tag memory through the rfid/read and rfid/write services, CRC-checked frames, retries and reconnection.</description>
  </class>
  <class name="rescue_drivers/Xsens" type="rescue_drivers::XsensNodelet" base_class_type="nodelet::Nodelet">
    <description>Xsens MTi/MTx/MTi-600 over Xbus: MTData2 output configuration, sensor_msgs/Imu and MagneticField, checksum-checked frames, reconnection.</description>
  </class>
  <class name="rescue_drivers/Joy" type="rescue_drivers::JoyNodelet" base_class_type="nodelet::Nodelet">
    <description>Joypad through the Linux joystick API as sensor_msgs/Joy, with autorepeat and reconnection.</description>
  </class>
  <class name="rescue_drivers/Teleop" type="rescue_drivers::TeleopNodelet" base_class_type="nodelet::Nodelet">
    <description>Joy to cmd_vel and the Lurker's relay commands, with a dead-man button and an input timeout.</description>
  </class>
  <class name="rescue_drivers/Mcu" type="rescue_drivers::McuNodelet" base_class_type="nodelet::Nodelet">
    <description>CardS12 MCU: wheel encoders and MCU state from CRC-checked sensor frames, drive commands from cmd_vel and lurker_cmd at a fixed rate, laser tilt, tag releaser service, watchdog trips reported and re-armed, reconnection.</description>
  </class>
  <class name="rescue_drivers/ThermalEye" type="rescue_drivers::ThermalEyeNodelet" base_class_type="nodelet::Nodelet">
    <description>ThermalEye 3600AS IR camera behind a V4L2 frame grabber (or a video file / image sequence for replay): 160x120 mono8 through image_transport with CameraInfo from a calibration file, no-signal frames dropped, reopening with back-off.</description>
  </class>
</library>
