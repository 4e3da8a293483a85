<library path="lib/librescue_drivers_nodelets">
  <class name="rescue_drivers/Hokuyo" type="rescue_drivers::HokuyoNodelet" base_class_type="nodelet::Nodelet">
    <description>Hokuyo URG-04LX over SCIP 2.0: checked replies, continuous MD scans as sensor_msgs/LaserScan with the device's angles and synchronised stamps, reconnection with back-off.</description>
  </class>
</library>
