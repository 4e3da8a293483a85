<!-- Re-runs one robot's estimators on a recorded run (a robot's bag, or make demo's demo.bag) with use_sim_time:
     only the agent's sensor topics are played (scans, IMU, encoders, MCU state, joint states, tag reads, camera
     images when recorded), so the recorded estimator outputs (odom, tf, edges, maps) are dropped and the launched
     nodes make them again. The way to tune on real data: change a config/*.yaml or pass a calibration, replay,
     compare. DRFID (it needs the reader's tag services), exploration and the team link stay off.
       roslaunch rescue_launch replay.launch bag:=/tmp/demo/demo.bag agent:=zerg1 robot:=zerg
       roslaunch rescue_launch replay.launch bag:=run.bag agent:=lurker1 robot:=lurker rate:=0.5 start:=30
     extra_topics:="/sim/zerg1/ground_truth" also plays those (e.g. a ground truth to compare against). -->
<launch>
  <arg name="bag"/>
  <arg name="agent" default="zerg1"/>
  <arg name="robot" default="zerg"/>  <!-- zerg, lurker or responder -->
  <arg name="rate" default="1.0"/>
  <arg name="start" default="0.0"/>   <!-- s into the bag -->
  <arg name="calibration" default=""/>
  <arg name="extra_topics" default=""/>
  <arg name="check" default="true"/>
  <arg name="sensors" value="$(eval {'zerg': 'scan imu/data imu/mag wheel_encoders mcu_state rfid/detections camera_color/image_raw camera_color/camera_info camera_thermal/image_raw camera_thermal/camera_info', 'lurker': 'scan scan_tilt imu/data imu/mag mcu_state joint_states rfid/detections camera_side/image_raw camera_color/image_raw camera_color/camera_info camera_thermal/image_raw camera_thermal/camera_info', 'responder': 'imu/data imu/mag rfid/detections'}[robot])"/>
  <arg name="topics" value="$(eval (' /' + agent + '/').join([''] + sensors.split()) + ' ' + extra_topics)"/>

  <param name="use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="$(arg agent)_player" output="screen" required="true"
        args="--clock -d 3 -r $(arg rate) -s $(arg start) $(arg bag) --topics $(arg topics)"/>
  <include if="$(eval robot == 'zerg')" file="$(find rescue_launch)/zerg.launch">
    <arg name="agent" value="$(arg agent)"/><arg name="drfid" value="false"/><arg name="calibration" value="$(arg calibration)"/><arg name="check" value="$(arg check)"/>
  </include>
  <include if="$(eval robot == 'lurker')" file="$(find rescue_launch)/lurker.launch">
    <arg name="agent" value="$(arg agent)"/><arg name="drfid" value="false"/><arg name="calibration" value="$(arg calibration)"/><arg name="check" value="$(arg check)"/>
  </include>
  <include if="$(eval robot == 'responder')" file="$(find rescue_launch)/pedestrian.launch">
    <arg name="agent" value="$(arg agent)"/><arg name="drfid" value="false"/><arg name="calibration" value="$(arg calibration)"/><arg name="check" value="$(arg check)"/>
  </include>
</launch>
