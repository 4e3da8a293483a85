<!-- A robot's device drivers (rescue_drivers nodelets), in the agent's namespace and nodelet manager, publishing the
     topics the rest of the stack reads: scan (and scan_tilt on the Lurker), imu/data + imu/mag, wheel_encoders
     (Zerg), mcu_state, rfid/detections with the rfid/read and rfid/write services, deploy_tag, camera_thermal; and
     taking cmd_vel, lurker_cmd (Lurker) and laser_tilt.
       emulate:=false  the real devices, at the paths given (udev names are best: /dev/serial/by-id/...)
       emulate:=true   each serial device replaced by its emulator on a pseudo-terminal (/tmp/<agent>_<device>),
                       fed by rescue_sim's /<agent>/device/* topics (start the simulator with device_agents
                       listing this agent); the emulated devices' clocks are the simulator's, so the drivers
                       take their stamps from them (device_clock_is_ros_time); the camera images then come from the simulator directly (a V4L2 grabber
                       cannot be emulated without a kernel module), unless thermal_source names a recording.
     Included by zerg.launch and lurker.launch with drivers:=true. -->
<launch>
  <arg name="agent" default="zerg1"/>
  <arg name="manager" default="manager"/>
  <arg name="robot" default="zerg"/>  <!-- zerg | lurker -->
  <arg name="emulate" default="false"/>
  <arg name="hokuyo_port" default="/dev/ttyACM0"/>
  <arg name="hokuyo_tilt_port" default="/dev/ttyACM1"/>  <!-- Lurker: the tilted laser for elevation mapping -->
  <arg name="xsens_port" default="/dev/ttyUSB1"/>
  <arg name="mcu_port" default="/dev/ttyUSB2"/>
  <arg name="rfid_port" default="/dev/ttyUSB0"/>
  <!-- ThermalEye: a V4L2 grabber (/dev/video0) or a recording; empty: no thermal camera driver. -->
  <arg name="thermal_source" default="$(eval '' if emulate else '/dev/video0')"/>
  <arg name="thermal_calibration" default="$(find rescue_drivers)/config/thermaleye_calibration.yaml"/>
  <arg name="lurker" value="$(eval robot == 'lurker')"/>
  <arg name="link" value="/tmp/$(arg agent)_"/>

  <group ns="$(arg agent)">
    <node pkg="nodelet" type="nodelet" name="hokuyo" args="load rescue_drivers/Hokuyo $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_drivers)/config/hokuyo.yaml"/>
      <param name="port" value="$(eval link + 'hokuyo' if emulate else hokuyo_port)"/>
      <param name="device_clock_is_ros_time" value="$(arg emulate)"/>
    </node>
    <node if="$(arg lurker)" pkg="nodelet" type="nodelet" name="hokuyo_tilt" args="load rescue_drivers/Hokuyo $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_drivers)/config/hokuyo.yaml"/>
      <param name="port" value="$(eval link + 'hokuyo_tilt' if emulate else hokuyo_tilt_port)"/>
      <param name="device_clock_is_ros_time" value="$(arg emulate)"/>
      <param name="frame_id" value="laser_tilt"/>
      <remap from="scan" to="scan_tilt"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="xsens" args="load rescue_drivers/Xsens $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_drivers)/config/xsens.yaml"/>
      <param name="port" value="$(eval link + 'xsens' if emulate else xsens_port)"/>
      <param name="device_clock_is_ros_time" value="$(arg emulate)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="mcu" args="load rescue_drivers/Mcu $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_drivers)/config/mcu.yaml"/>
      <param name="port" value="$(eval link + 'mcu' if emulate else mcu_port)"/>
      <param name="device_clock_is_ros_time" value="$(arg emulate)"/>
      <param name="robot" value="$(arg robot)"/>
      <param if="$(arg lurker)" name="laser_tilt_joint" value="laser_tilt_joint"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="rfid_reader" args="load rescue_drivers/RfidReader $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_drivers)/config/rfid_reader.yaml"/>
      <param name="port" value="$(eval link + 'rfid' if emulate else rfid_port)"/>
    </node>
    <node if="$(eval thermal_source != '')" pkg="nodelet" type="nodelet" name="thermaleye" args="load rescue_drivers/ThermalEye $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_drivers)/config/thermaleye.yaml"/>
      <param name="source" value="$(arg thermal_source)"/>
      <param name="calibration_file" value="$(arg thermal_calibration)"/>
    </node>

    <!-- The emulated twins, between the simulator's device topics and the drivers. -->
    <group if="$(arg emulate)">
      <node pkg="rescue_drivers" type="hokuyo_emulator" name="hokuyo_emulator" output="screen">
        <param name="link" value="$(arg link)hokuyo"/>
        <remap from="scan_in" to="device/scan"/>
      </node>
      <node if="$(arg lurker)" pkg="rescue_drivers" type="hokuyo_emulator" name="hokuyo_tilt_emulator" output="screen">
        <param name="link" value="$(arg link)hokuyo_tilt"/>
        <remap from="scan_in" to="device/scan_tilt"/>
      </node>
      <node pkg="rescue_drivers" type="xsens_emulator" name="xsens_emulator" output="screen">
        <param name="link" value="$(arg link)xsens"/>
        <remap from="imu_in" to="device/imu/data"/>
      </node>
      <node pkg="rescue_drivers" type="mcu_emulator" name="mcu_emulator" output="screen">
        <param name="link" value="$(arg link)mcu"/>
        <param name="robot" value="$(arg robot)"/>
        <param name="feed" value="true"/>
        <remap from="wheel_encoders_in" to="device/wheel_encoders"/>
        <remap from="mcu_state_in" to="device/mcu_state"/>
        <remap from="cmd_vel_out" to="device/cmd_vel"/>
        <remap from="lurker_cmd_out" to="device/lurker_cmd"/>
        <remap from="deploy_tag_out" to="device/deploy_tag"/>
      </node>
      <node pkg="rescue_drivers" type="rfid_emulator" name="rfid_emulator" output="screen">
        <param name="link" value="$(arg link)rfid"/>
        <param name="memory_service" value="device/rfid"/>
        <param name="reach_hold" value="0.3"/>  <!-- s of sim time: the simulated reader reports at 5 Hz -->
        <remap from="detections_in" to="device/rfid/detections"/>
      </node>
    </group>
  </group>
</launch>
