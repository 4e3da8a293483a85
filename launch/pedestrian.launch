<!-- A human responder with a body-worn IMU in its own namespace: nodelet manager, pedestrian dead reckoning (steps
     + compass heading -> displacement) and Kalman dead reckoning (-> <agent>/odom -> <agent>/base_link).
     roslaunch rescue_launch pedestrian.launch agent:=responder1 -->
<launch>
  <arg name="agent" default="responder1"/>
  <!-- The team link (rescue_link): this agent's bridge to the command post over MQTT, started with team_link:=true;
       on a real team, with the robot's own ROS master. Its routes file says what crosses; link_dir holds its outbox. -->
  <arg name="team_link" default="false"/>
  <arg name="broker_host" default="127.0.0.1"/>  <!-- the command post's broker (through the simulator's radio gate in the demo) -->
  <arg name="broker_port" default="1883"/>
  <arg name="link_routes" default="$(find rescue_link)/config/routes/responder.yaml"/>
  <arg name="link_dir" default="$(env HOME)/.ros/rescue_link"/>
  <arg name="link_reconnect_max" default="5.0"/>  <!-- s, longest wait between connection attempts -->
  <!-- Who is in reach, for the DRFID agent's exchange (rescue_msgs/RadioLinks): by default the bridge's report when
       there is a bridge; empty: every agent counts as linked. Robot components never read the simulator's /sim/radio. -->
  <arg name="radio_links_topic" default="$(eval '/' + agent + '/team_link/links' if team_link else '')"/>
  <arg name="manager" default="manager"/>
  <arg name="drfid" default="true"/>
  <!-- A team list (e.g. the rescue_sim scenario) giving this agent's start in the map, for DRFID's local correction;
       empty: the agent starts at the map's origin. -->
  <arg name="agents_file" default=""/>
  <!-- The robot's description (rescue_description): base_link -> every sensor from its URDF through
       robot_state_publisher, a calibration file's measured mounts in place of the nominal ones (the simulator
       places its sensors from the same <agent>/robot_description). -->
  <arg name="calibration" default=""/>
  <arg name="description" default="true"/>  <!-- false when something else publishes the robot's internal tf -->
  <include if="$(arg description)" file="$(find rescue_description)/launch/description.launch">
    <arg name="agent" value="$(arg agent)"/>
    <arg name="robot" value="responder"/>
    <arg name="calibration" value="$(arg calibration)"/>
  </include>
  <!-- The bring-up check (rescue_launch bringup_check): every frame, topic, service and joint this agent's nodes
       need; logs what is missing, stale or too slow, and keeps reporting on /diagnostics. -->
  <arg name="check" default="true"/>
  <node if="$(arg check)" ns="$(arg agent)" pkg="rescue_launch" type="bringup_check" name="bringup_check" output="screen">
    <param name="agent" value="$(arg agent)"/>
    <param name="role" value="responder"/>
  </node>
  <group ns="$(arg agent)">
    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="pdr" args="load rescue_slam/Pdr $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/pdr.yaml"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="dead_reckoning" args="load rescue_slam/DeadReckoning $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/dead_reckoning.yaml"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="rfid_edge_estimator" args="load rescue_slam/RfidEdgeEstimator $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/rfid_edge_estimator.yaml"/>
      <param name="rearm_distance" value="0.6"/>  <!-- 2 d_M, human -->
      <!-- With DRFID the edge must reach the agent while the tag is under the reader; the next step (0.5 s, 0.7 m
           on) comes too late, so reads are not held for it. -->
      <param if="$(arg drfid)" name="max_read_wait" value="0.0"/>
    </node>
    <!-- DRFID-SLAM: the graph shared through the tags' memory (needs the reader's rfid/read and rfid/write). In a
         process of its own: its service calls to the reader must never hold up the pose tracker. -->
    <node if="$(arg drfid)" pkg="nodelet" type="nodelet" name="drfid_agent" args="standalone rescue_slam/DrfidAgent" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/drfid_agent.yaml"/>
      <param name="radio_links_topic" value="$(arg radio_links_topic)"/>
      <param if="$(eval agents_file != '')" name="team_file" value="$(arg agents_file)"/>
    </node>
  </group>
  <include if="$(arg team_link)" file="$(find rescue_link)/launch/team_link.launch">
    <arg name="agent" value="$(arg agent)"/>
    <arg name="routes_file" value="$(arg link_routes)"/>
    <arg name="broker_host" value="$(arg broker_host)"/>
    <arg name="broker_port" value="$(arg broker_port)"/>
    <arg name="link_dir" value="$(arg link_dir)"/>
    <arg name="reconnect_max" value="$(arg link_reconnect_max)"/>
  </include>
</launch>
