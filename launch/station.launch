<!-- The command post's RFID-SLAM station: joint graph of every agent's RFID edges, corrected trajectories and the
     map -> <agent>/odom transforms. The agents and their entry poses come from a file with an `agents` list
     ({name, type, start: [x, y, theta]}); a rescue_sim scenario file is one.
     roslaunch rescue_launch station.launch agents_file:=my_team.yaml -->
<launch>
  <!-- default: the demo scenario's team (for a try in the simulator) -->
  <arg name="agents_file" default="$(find rescue_sim)/scenarios/demo.yaml"/>
  <arg name="global_map_prefix" default=""/>  <!-- PGM + YAML + PNG of the global grid, e.g. /tmp/global_grid -->
  <!-- The monitoring agent (rescue_explore/MonitoringAgent): sends exploring robots out of local minima with a
       multi-robot plan over the tag graph. monitored_robots: a YAML list of their namespaces, e.g. "[zerg1, zerg2]". -->
  <arg name="monitoring" default="false"/>
  <arg name="monitored_robots" default="[]"/>
  <!-- The mission store (SQLite, WAL): the command post's deliveries, the station's graph (edges, alignments, kept
       odometry, last solution) and the victim registry's victims share this file, each in its own tables; a
       restarted station, registry or command post reloads it and carries on. A new mission needs a new file (e.g.
       mission_database:=$HOME/missions/2026-12-21.db). Empty: each in memory only. -->
  <arg name="mission_database" default="$(env HOME)/.ros/rescue_mission.db"/>
  <!-- The victim registry (rescue_victim/VictimRegistry): these robots' victim/detections, e.g. "[zerg1, lurker1]". -->
  <arg name="victim_robots" default="[]"/>
  <arg name="victim_database" default="$(arg mission_database)"/>
  <!-- Operators' map annotations (blocked / free / hazard areas; rescue_gui's EditMap tool), kept in this YAML file. -->
  <arg name="annotations_file" default="$(env HOME)/.ros/rescue_map_annotations.yaml"/>
  <!-- The command post's GPX ingest server for the responders' wearables and its mission store (rescue_command). -->
  <arg name="command_post" default="true"/>
  <arg name="devices_file" default="$(find rescue_command)/config/devices.yaml"/>  <!-- the demo's tokens -->
  <arg name="command_post_host" default="127.0.0.1"/>
  <arg name="command_post_port" default="8470"/>
  <arg name="export_dir" default=""/>  <!-- the command post's exports at shutdown (GPX, GeoJSON, GeoTIFF) -->
  <!-- The team link (rescue_link): the command post's bridge (/station/team_link) to the agents' bridges over MQTT,
       team_link:=true, with link_peers the agents it hears ("[zerg1, responder1]"). agent_topic_prefix: where the
       station and the victim registry hear the agents' topics ("": their own names; the simulator's one-master demo
       uses /link, where its bridge publishes them). The monitoring agent then learns who is in reach from it. -->
  <arg name="team_link" default="false"/>
  <arg name="link_peers" default="[]"/>
  <arg name="link_routes" default="$(find rescue_link)/config/routes/station.yaml"/>
  <arg name="broker_host" default="127.0.0.1"/>
  <arg name="broker_port" default="1883"/>
  <arg name="link_dir" default="$(env HOME)/.ros/rescue_link"/>
  <arg name="agent_topic_prefix" default=""/>
  <arg name="radio_links_topic" default="$(eval '/station/team_link/links' if team_link else '')"/>
  <group ns="station">
    <include if="$(arg command_post)" file="$(find rescue_command)/launch/command_post.launch">
      <arg name="team_file" value="$(arg agents_file)"/>
      <arg name="database" value="$(arg mission_database)"/>
      <arg name="devices_file" value="$(arg devices_file)"/>
      <arg name="host" value="$(arg command_post_host)"/>
      <arg name="port" value="$(arg command_post_port)"/>
      <arg name="export_dir" value="$(arg export_dir)"/>
    </include>
    <node pkg="nodelet" type="nodelet" name="manager" args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="rfid_slam_station" args="load rescue_slam/RfidSlamStation manager" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/rfid_slam_station.yaml"/>
      <param name="team_file" value="$(arg agents_file)"/>  <!-- only its `agents` list is read -->
      <param name="database" value="$(arg mission_database)"/>
      <param name="agent_topic_prefix" value="$(arg agent_topic_prefix)"/>
    </node>
    <!-- The global occupancy grid from the robots' scans along the corrected trajectories. -->
    <node pkg="nodelet" type="nodelet" name="global_grid" args="load rescue_mapping/GlobalGrid manager" output="screen">
      <rosparam command="load" file="$(find rescue_mapping)/config/global_grid.yaml"/>
      <param name="team_file" value="$(arg agents_file)"/>
      <param name="save_prefix" value="$(arg global_map_prefix)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="victim_registry" args="load rescue_victim/VictimRegistry manager" output="screen">
      <rosparam command="load" file="$(find rescue_victim)/config/victim_registry.yaml"/>
      <rosparam param="agents" subst_value="true">$(arg victim_robots)</rosparam>
      <param name="database" value="$(arg victim_database)"/>
      <param name="agent_topic_prefix" value="$(arg agent_topic_prefix)"/>
      <param name="team_file" value="$(arg agents_file)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="map_annotations" args="load rescue_mapping/MapAnnotations manager" output="screen">
      <rosparam command="load" file="$(find rescue_mapping)/config/map_annotations.yaml"/>
      <param name="file" value="$(arg annotations_file)"/>
    </node>
    <node if="$(arg monitoring)" pkg="nodelet" type="nodelet" name="monitoring_agent" args="load rescue_explore/MonitoringAgent manager" output="screen">
      <rosparam command="load" file="$(find rescue_explore)/config/monitoring_agent.yaml"/>
      <param name="radio_links_topic" value="$(arg radio_links_topic)"/>
      <rosparam param="robots" subst_value="true">$(arg monitored_robots)</rosparam>
    </node>
  </group>
  <include if="$(arg team_link)" file="$(find rescue_link)/launch/team_link.launch">
    <arg name="agent" value="station"/>
    <arg name="peers" value="$(arg link_peers)"/>
    <arg name="routes_file" value="$(arg link_routes)"/>
    <arg name="broker_host" value="$(arg broker_host)"/>
    <arg name="broker_port" value="$(arg broker_port)"/>
    <arg name="link_dir" value="$(arg link_dir)"/>
  </include>
</launch>
