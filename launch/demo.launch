<!-- The demo mission: the simulator with the default scenario and every stack component that exists, recorded.
     `make demo` runs it headless and writes out/report.md; `make demo-rviz` adds rviz. -->
<launch>
  <arg name="scenario" default="$(find rescue_sim)/scenarios/demo.yaml"/>
  <arg name="realtime_factor" default="8.0"/>
  <arg name="bag" default="$(env HOME)/rescue_demo.bag"/>
  <arg name="record" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="publish_images" default="true"/>  <!-- colour and thermal cameras: the victim detectors need them -->
  <arg name="operator_marks" default="$(find rescue_launch)/config/demo_operator_marks.yaml"/>
  <arg name="map_dir" default="/tmp"/>  <!-- where the maps go (global grid, elevation PNGs, OctoMap .bt) -->
  <!-- The robots' sensors through their real drivers (rescue_drivers) and device emulators fed by the simulator
       (serial protocols on pseudo-terminals), instead of straight from the simulator. -->
  <arg name="emulated_drivers" default="false"/>
  <!-- The simulator waits for the stack (pacing): the same scenario gives the same report, loaded machine or not. -->
  <arg name="pace" default="true"/>
  <!-- The Lurker explores (lurker1's mode in the scenario must say the same: explore, or route with false). -->
  <arg name="lurker_explore" default="true"/>
  <!-- The command post's GPX server (the responders' wearables post to it) and the reports they send. -->
  <arg name="command_post_port" default="8470"/>
  <arg name="responder_reports" default="$(find rescue_launch)/config/demo_responder_reports.yaml"/>
  <arg name="joypad" default=""/>  <!-- the command post's joypad device for RoboGui, e.g. /dev/input/js0 -->
  <!-- Radio-true operation (rescue_link): every agent's RFID edges, odometry and victim reports reach the command
       post only through its team_link bridge over MQTT (Mosquitto on broker_port), and only while the simulated radio
       links the agent to the command post (the radio gate opens and closes each agent's proxy on
       first_proxy_port + i). A perfect-link station beside the real one hears the agents directly: the report compares
       the two graphs. radio_link:=false: everything over the one ROS master, as before. -->
  <arg name="radio_link" default="true"/>
  <arg name="broker_port" default="18830"/>
  <arg name="first_proxy_port" default="18840"/>
  <arg name="toxiproxy_port" default="8474"/>
  <arg name="toxiproxy_server" default="$(optenv TOXIPROXY_SERVER '')"/>
  <arg name="link_dir" default="$(arg map_dir)/link"/>
  <arg name="team" value="[zerg1, zerg2, lurker1, responder1, responder2]"/>

  <include file="$(find rescue_launch)/sim.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="publish_images" value="$(arg publish_images)"/>
    <arg name="shutdown_when_finished" value="true"/>
    <arg name="required" value="$(eval not radio_link)"/>  <!-- with the link, the radio gate ends the run -->
    <arg name="truth_odom_agents" value="[]"/>
    <arg name="publish_start_transforms" value="false"/>  <!-- the station publishes map -> <agent>/odom -->
    <arg name="device_agents" value="$(eval '[zerg1, zerg2, lurker1]' if emulated_drivers else '[]')"/>
    <arg name="pace" value="$(arg pace)"/>
    <!-- The recorder must hear the run from its first step. -->
    <arg name="wait_for_subscribers" value="$(eval '[/sim/zerg1/ground_truth, /sim/zerg2/ground_truth, /sim/lurker1/ground_truth, /sim/responder1/ground_truth, /sim/responder2/ground_truth, /sim/tag_drops]' if record else '[]')"/>
    <arg name="wait_for" value="[/zerg1/scan_matcher, /zerg2/scan_matcher, /lurker1/visual_odometry, /lurker1/elevation_mapper, /responder1/pdr, /responder2/pdr, /zerg1/rfid_edge_estimator, /zerg2/rfid_edge_estimator, /lurker1/rfid_edge_estimator, /responder1/rfid_edge_estimator, /responder2/rfid_edge_estimator, /zerg1/drfid_agent, /zerg2/drfid_agent, /lurker1/drfid_agent, /responder1/drfid_agent, /responder2/drfid_agent]"/>
    <arg name="first_wait" value="60.0"/>  <!-- a cold start of 16 consumers on a loaded 2-core machine can take longer than 10 s -->
  </include>

  <!-- RFID-SLAM at the command post: the team and its entry poses are the scenario's agents list. -->
  <include file="$(find rescue_launch)/station.launch">
    <arg name="agents_file" value="$(arg scenario)"/>
    <arg name="global_map_prefix" value="$(arg map_dir)/global_grid"/>
    <arg name="monitoring" value="true"/>
    <arg name="monitored_robots" value="[zerg1, zerg2, lurker1]"/>
    <arg name="victim_robots" value="[zerg1, zerg2, lurker1, responder1, responder2]"/>
    <arg name="annotations_file" value="$(arg map_dir)/map_annotations.yaml"/>
    <arg name="mission_database" value="$(arg map_dir)/mission.db"/>
    <arg name="command_post_port" value="$(arg command_post_port)"/>
    <arg name="export_dir" value="$(arg map_dir)/../export"/>
    <arg name="team_link" value="$(arg radio_link)"/>
    <arg name="link_peers" value="$(arg team)"/>
    <arg name="link_routes" value="$(find rescue_link)/config/routes/sim_station.yaml"/>
    <arg name="broker_port" value="$(arg broker_port)"/>
    <arg name="link_dir" value="$(arg link_dir)"/>
    <arg name="agent_topic_prefix" value="$(eval '/link' if radio_link else '')"/>
  </include>
  <group if="$(arg radio_link)">
    <node pkg="rescue_link" type="broker" name="team_broker" args="--port $(arg broker_port) --dir $(arg link_dir)/broker" output="screen"/>
    <node pkg="rescue_sim" type="radio_gate" name="radio_gate" output="screen" required="true">
      <rosparam command="load" file="$(find rescue_sim)/config/radio_gate.yaml"/>
      <rosparam param="agents" subst_value="true">$(arg team)</rosparam>
      <param name="broker_port" value="$(arg broker_port)"/>
      <param name="first_port" value="$(arg first_proxy_port)"/>
      <param name="toxiproxy_port" value="$(arg toxiproxy_port)"/>
      <param name="toxiproxy_server" value="$(arg toxiproxy_server)"/>
      <rosparam param="settle_topics">[/station/rfid_graph, /perfect_link/rfid_graph]</rosparam>
      <!-- The global grid's last loop closure, over every keyframe of the mission, on the settled corrected paths. -->
      <rosparam param="end_services">[/station/global_grid/close_loops]</rosparam>
    </node>
    <!-- The reference: the station as it would be with a perfect link (every agent's own topics, no tf, no store). -->
    <group ns="perfect_link">
      <node pkg="nodelet" type="nodelet" name="rfid_slam_station" args="standalone rescue_slam/RfidSlamStation" output="screen">
        <rosparam command="load" file="$(find rescue_slam)/config/rfid_slam_station.yaml"/>
        <param name="team_file" value="$(arg scenario)"/>
        <param name="publish_tf" value="false"/>
        <param name="graph_period" value="2.0"/>
      </node>
    </group>
  </group>

  <!-- Pose tracking: slip-sensitive wheel odometry + scan matching on the Zergs, visual odometry on the Lurker,
       PDR on the responders. -->
  <include file="$(find rescue_launch)/zerg.launch"><arg name="agent" value="zerg1"/><arg name="team_link" value="$(arg radio_link)"/><arg name="broker_port" value="$(eval first_proxy_port + 0)"/><arg name="link_routes" value="$(find rescue_link)/config/routes/sim_agent.yaml"/><arg name="link_dir" value="$(arg link_dir)"/><arg name="link_reconnect_max" value="0.5"/><arg name="agents_file" value="$(arg scenario)"/><arg name="emulate" value="$(arg emulated_drivers)"/><arg name="explore" value="true"/><arg name="teammates" value="[zerg1, zerg2, lurker1]"/></include>
  <include file="$(find rescue_launch)/zerg.launch"><arg name="agent" value="zerg2"/><arg name="team_link" value="$(arg radio_link)"/><arg name="broker_port" value="$(eval first_proxy_port + 1)"/><arg name="link_routes" value="$(find rescue_link)/config/routes/sim_agent.yaml"/><arg name="link_dir" value="$(arg link_dir)"/><arg name="link_reconnect_max" value="0.5"/><arg name="agents_file" value="$(arg scenario)"/><arg name="emulate" value="$(arg emulated_drivers)"/><arg name="explore" value="true"/><arg name="teammates" value="[zerg1, zerg2, lurker1]"/></include>
  <include file="$(find rescue_launch)/lurker.launch">
    <arg name="agent" value="lurker1"/>
    <arg name="team_link" value="$(arg radio_link)"/>
    <arg name="broker_port" value="$(eval first_proxy_port + 2)"/>
    <arg name="link_routes" value="$(find rescue_link)/config/routes/sim_agent.yaml"/>
    <arg name="link_dir" value="$(arg link_dir)"/>
    <arg name="link_reconnect_max" value="0.5"/>
    <arg name="agents_file" value="$(arg scenario)"/>
    <arg name="emulate" value="$(arg emulated_drivers)"/>
    <arg name="elevation_image_prefix" value="$(arg map_dir)/lurker1_elevation"/>
    <arg name="octomap_bt" value="$(arg map_dir)/lurker1_octomap.bt"/>
    <arg name="explore" value="$(arg lurker_explore)"/>
    <arg name="teammates" value="[zerg1, zerg2, lurker1]"/>
  </include>
  <include file="$(find rescue_launch)/pedestrian.launch"><arg name="agent" value="responder1"/><arg name="team_link" value="$(arg radio_link)"/><arg name="broker_port" value="$(eval first_proxy_port + 3)"/><arg name="link_routes" value="$(find rescue_link)/config/routes/sim_agent.yaml"/><arg name="link_dir" value="$(arg link_dir)"/><arg name="link_reconnect_max" value="0.5"/><arg name="agents_file" value="$(arg scenario)"/></include>
  <include file="$(find rescue_launch)/pedestrian.launch"><arg name="agent" value="responder2"/><arg name="team_link" value="$(arg radio_link)"/><arg name="broker_port" value="$(eval first_proxy_port + 4)"/><arg name="link_routes" value="$(find rescue_link)/config/routes/sim_agent.yaml"/><arg name="link_dir" value="$(arg link_dir)"/><arg name="link_reconnect_max" value="0.5"/><arg name="agents_file" value="$(arg scenario)"/></include>
  <!-- The responders' wearables: their PDR track, tag reads and reports to the command post over the GPX protocol
       (tokens: rescue_command/config/devices.yaml). -->
  <include file="$(find rescue_command)/launch/wearable_feed.launch">
    <arg name="agent" value="responder1"/><arg name="token" value="demo-token-responder1-6f1c9a"/>
    <arg name="team_file" value="$(arg scenario)"/><arg name="server" value="http://127.0.0.1:$(arg command_post_port)"/>
    <arg name="queue" value="$(arg map_dir)/responder1_wearable_queue.db"/><arg name="reports_file" value="$(arg responder_reports)"/>
  </include>
  <include file="$(find rescue_command)/launch/wearable_feed.launch">
    <arg name="agent" value="responder2"/><arg name="token" value="demo-token-responder2-b27e04"/>
    <arg name="team_file" value="$(arg scenario)"/><arg name="server" value="http://127.0.0.1:$(arg command_post_port)"/>
    <arg name="queue" value="$(arg map_dir)/responder2_wearable_queue.db"/><arg name="reports_file" value="$(arg responder_reports)"/>
  </include>

  <include if="$(arg record)" file="$(find rescue_launch)/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="topics" value="/sim/zerg1/ground_truth /sim/zerg2/ground_truth /sim/lurker1/ground_truth /sim/responder1/ground_truth /sim/responder2/ground_truth /sim/tag_drops"/>
  </include>
  <!-- The operator marks a collapsed corridor 20 s in, as with IncidentCommander's Edit map tool; the robots' planners
       avoid it from then on (the report checks). operator_marks:="" for none. -->
  <node unless="$(eval operator_marks == '')" pkg="rescue_mapping" type="mark_areas.py" name="operator_marks" output="screen">
    <param name="file" value="$(arg operator_marks)"/>
    <param name="delay" value="20.0"/>
  </node>
  <!-- The command post's status page as a browser shows it, near the end of the mission, for the report. -->
  <node pkg="rescue_command" type="page_screenshot" name="page_screenshot" output="screen">
    <param name="scenario" value="$(arg scenario)"/>  <!-- at 90 % of its duration -->
    <param name="output" value="$(arg map_dir)/../status_page.png"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find rescue_launch)/rviz/demo.rviz"/>
  <!-- RoboGui's joypad mapping, and the command post's joypad itself when a device is given (joypad:=/dev/input/js0):
       it drives the robot selected in RoboGui. -->
  <rosparam ns="/rescue_gui/pad" command="load" file="$(find rescue_drivers)/config/teleop.yaml"/>
  <group unless="$(eval joypad == '')" ns="operator">
    <node pkg="nodelet" type="nodelet" name="joy" args="standalone rescue_drivers/Joy" output="screen">
      <rosparam command="load" file="$(find rescue_drivers)/config/joy.yaml"/>
      <param name="device" value="$(arg joypad)"/>
    </node>
  </group>
</launch>
