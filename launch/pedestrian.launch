<!-- A human responder with a body-worn IMU in its own namespace: nodelet manager, pedestrian dead reckoning (steps
     + compass heading -> displacement) and Kalman dead reckoning (-> <agent>/odom -> <agent>/base_link).
     roslaunch rescue_launch pedestrian.launch agent:=responder1 -->
<launch>
  <!-- The radio's link report for the DRFID agent's exchange (rescue_msgs/RadioLinks; /sim/radio in the simulator).
       Empty: every agent counts as linked. -->
  <arg name="radio_links_topic" default=""/>
  <arg name="agent" default="responder1"/>
  <arg name="manager" default="manager"/>
  <arg name="drfid" default="true"/>
  <!-- A team list (e.g. the rescue_sim scenario) giving this agent's start in the map, for DRFID's local correction;
       empty: the agent starts at the map's origin. -->
  <arg name="agents_file" default=""/>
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
</launch>
