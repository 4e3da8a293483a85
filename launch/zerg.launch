<!-- A Zerg (4WD skid-steer robot) in its own namespace: nodelet manager, slip-sensitive wheel odometry (wheel
     encoders + IMU yaw -> displacement, slip_state; slip_detection:=false for the plain mean of the wheels) and either the scan matcher (scan + displacement -> <agent>/odom -> <agent>/base_link, default) or
     plain Kalman dead reckoning (displacement -> <agent>/odom -> <agent>/base_link, scan_matching:=false).
     Its sensor topics come from the robot's drivers or from rescue_sim.
     roslaunch rescue_launch zerg.launch agent:=zerg1 -->
<launch>
  <arg name="agent" default="zerg1"/>
  <!-- The team link (rescue_link): this agent's bridge to the command post over MQTT, started with team_link:=true;
       on a real team, with the robot's own ROS master. Its routes file says what crosses; link_dir holds its outbox. -->
  <arg name="team_link" default="false"/>
  <arg name="broker_host" default="127.0.0.1"/>  <!-- the command post's broker (through the simulator's radio gate in the demo) -->
  <arg name="broker_port" default="1883"/>
  <arg name="link_routes" default="$(find rescue_link)/config/routes/robot.yaml"/>
  <arg name="link_dir" default="$(env HOME)/.ros/rescue_link"/>
  <arg name="link_reconnect_max" default="5.0"/>  <!-- s, longest wait between connection attempts -->
  <!-- Who is in reach, for the DRFID agent's exchange (rescue_msgs/RadioLinks): by default the bridge's report when
       there is a bridge; empty: every agent counts as linked. Robot components never read the simulator's /sim/radio. -->
  <arg name="radio_links_topic" default="$(eval '/' + agent + '/team_link/links' if team_link else '')"/>
  <arg name="manager" default="manager"/>
  <!-- Device drivers (launch/drivers.launch): drivers:=false when the sensor topics come from rescue_sim or a bag;
       drivers:=true on the robot (device paths as the *_port arguments); emulate:=true for the drivers against
       their emulators fed by rescue_sim (sim.launch device_agents:="[<agent>]"). -->
  <arg name="emulate" default="false"/>
  <arg name="drivers" default="$(arg emulate)"/>
  <arg name="hokuyo_port" default="/dev/ttyACM0"/>
  <arg name="xsens_port" default="/dev/ttyUSB1"/>
  <arg name="mcu_port" default="/dev/ttyUSB2"/>
  <arg name="rfid_port" default="/dev/ttyUSB0"/>
  <arg name="thermal_source" default="$(eval '' if emulate else '/dev/video0')"/>
  <arg name="drfid" default="true"/>
  <!-- A team list (e.g. the rescue_sim scenario) giving this agent's start in the map, for DRFID's local correction;
       empty: the agent starts at the map's origin. -->
  <arg name="agents_file" default=""/>
  <arg name="scan_matching" default="true"/>
  <arg name="slip_detection" default="true"/>
  <arg name="mapping" default="true"/>  <!-- the local rolling occupancy grid (rescue_mapping) -->
  <!-- The robot explores by itself (rescue_explore/LocalExplorer on local_costmap; needs mapping): cmd_vel, tag
       releases and the tags' pose memory. In the simulator its scenario entry says mode: explore. -->
  <arg name="explore" default="false"/>
  <!-- With explore: the robot's topological map (rescue_explore/TopoMap) merges these teammates' maps, e.g.
       "[zerg1, zerg2]" (itself is skipped). -->
  <arg name="teammates" default="[]"/>
  <!-- Victim detection (rescue_victim): evidence from camera_color and camera_thermal placed on the scan, the MRF
       detector's reports on victim/detections for the station's registry. -->
  <arg name="victims" default="true"/>
  <arg name="victim_model" default="$(find rescue_victim)/config/victim_model.yaml"/>
  <!-- The robot's description (rescue_description): base_link -> every sensor from its URDF through
       robot_state_publisher, a calibration file's measured mounts in place of the nominal ones (the simulator
       places its sensors from the same <agent>/robot_description). -->
  <arg name="calibration" default=""/>
  <arg name="description" default="true"/>  <!-- false when something else publishes the robot's internal tf -->
  <include if="$(arg description)" file="$(find rescue_description)/launch/description.launch">
    <arg name="agent" value="$(arg agent)"/>
    <arg name="robot" value="zerg"/>
    <arg name="calibration" value="$(arg calibration)"/>
  </include>
  <!-- The bring-up check (rescue_launch bringup_check): every frame, topic, service and joint this agent's nodes
       need; logs what is missing, stale or too slow, and keeps reporting on /diagnostics. -->
  <arg name="check" default="true"/>
  <node if="$(arg check)" ns="$(arg agent)" pkg="rescue_launch" type="bringup_check" name="bringup_check" output="screen">
    <param name="agent" value="$(arg agent)"/>
    <param name="role" value="zerg"/>
  </node>
  <group ns="$(arg agent)">
    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
    <node if="$(arg victims)" pkg="nodelet" type="nodelet" name="evidence_extractor" args="load rescue_victim/EvidenceExtractor $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_victim)/config/evidence_extractor.yaml"/>
    </node>
    <node if="$(arg victims)" pkg="nodelet" type="nodelet" name="victim_detector" args="load rescue_victim/VictimDetector $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_victim)/config/victim_detector.yaml"/>
      <param name="model_file" value="$(arg victim_model)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="wheel_odometry" args="load rescue_slam/WheelOdometry $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/wheel_odometry.yaml"/>
      <param if="$(arg slip_detection)" name="slip_model" value="$(find rescue_slam)/config/slip_tree.yaml"/>
    </node>
    <node if="$(arg scan_matching)" pkg="nodelet" type="nodelet" name="scan_matcher" args="load rescue_slam/ScanMatcher $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/scan_matcher.yaml"/>
    </node>
    <!-- Beside the scan matcher, the wheel odometry alone on wheel_odom (no tf): a baseline for reports and a
         fallback an operator can switch to. -->
    <node if="$(arg scan_matching)" pkg="nodelet" type="nodelet" name="wheel_dead_reckoning" args="load rescue_slam/DeadReckoning $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/dead_reckoning.yaml"/>
      <param name="publish_tf" value="false"/>
      <remap from="odom" to="wheel_odom"/>
    </node>
    <node unless="$(arg scan_matching)" pkg="nodelet" type="nodelet" name="dead_reckoning" args="load rescue_slam/DeadReckoning $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/dead_reckoning.yaml"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="rfid_edge_estimator" args="load rescue_slam/RfidEdgeEstimator $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/rfid_edge_estimator.yaml"/>
      <remap if="$(arg scan_matching)" from="displacement" to="scan_matcher/displacement"/>
    </node>
    <node if="$(arg mapping)" pkg="nodelet" type="nodelet" name="local_grid" args="load rescue_mapping/LocalGrid $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_mapping)/config/local_grid.yaml"/>
    </node>
    <node if="$(arg explore)" pkg="nodelet" type="nodelet" name="local_explorer" args="load rescue_explore/LocalExplorer $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_explore)/config/local_explorer.yaml"/>
      <param if="$(eval agents_file != '')" name="team_file" value="$(arg agents_file)"/>
    </node>
    <node if="$(arg explore)" pkg="nodelet" type="nodelet" name="topo_map" args="load rescue_explore/TopoMap $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_explore)/config/topo_map.yaml"/>
      <rosparam param="teammates" subst_value="true">$(arg teammates)</rosparam>
      <param if="$(eval agents_file != '')" name="team_file" value="$(arg agents_file)"/>
    </node>
    <!-- DRFID-SLAM: the graph shared through the tags' memory (needs the reader's rfid/read and rfid/write). In a
         process of its own: its service calls to the reader must never hold up the pose tracker. -->
    <node if="$(arg drfid)" pkg="nodelet" type="nodelet" name="drfid_agent" args="standalone rescue_slam/DrfidAgent" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/drfid_agent.yaml"/>
      <param name="radio_links_topic" value="$(arg radio_links_topic)"/>
      <param if="$(eval agents_file != '')" name="team_file" value="$(arg agents_file)"/>
    </node>
  </group>
  <include if="$(arg drivers)" file="$(find rescue_launch)/drivers.launch">
    <arg name="agent" value="$(arg agent)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="robot" value="zerg"/>
    <arg name="emulate" value="$(arg emulate)"/>
    <arg name="hokuyo_port" value="$(arg hokuyo_port)"/>
    <arg name="xsens_port" value="$(arg xsens_port)"/>
    <arg name="mcu_port" value="$(arg mcu_port)"/>
    <arg name="rfid_port" value="$(arg rfid_port)"/>
    <arg name="thermal_source" value="$(arg thermal_source)"/>
  </include>
  <include if="$(arg team_link)" file="$(find rescue_link)/launch/team_link.launch">
    <arg name="agent" value="$(arg agent)"/>
    <arg name="routes_file" value="$(arg link_routes)"/>
    <arg name="broker_host" value="$(arg broker_host)"/>
    <arg name="broker_port" value="$(arg broker_port)"/>
    <arg name="link_dir" value="$(arg link_dir)"/>
    <arg name="reconnect_max" value="$(arg link_reconnect_max)"/>
  </include>
</launch>
