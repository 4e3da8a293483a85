<!-- One agent's team_link bridge (rescue_link/scripts/team_link), in the agent's namespace: relays the routes file's
     topics between this ROS master and the team over MQTT (Mosquitto at broker_host:broker_port), with its outbox and
     inbox in link_dir. Its ~links (rescue_msgs/RadioLinks: who is in reach) is /<agent>/team_link/links.
     roslaunch rescue_link team_link.launch agent:=zerg1 routes_file:=$(rospack find rescue_link)/config/routes/robot.yaml -->
<launch>
  <arg name="agent"/>
  <arg name="routes_file" default="$(find rescue_link)/config/routes/robot.yaml"/>
  <arg name="peers" default="[station]"/>  <!-- the command post lists its robots and responders -->
  <arg name="broker_host" default="127.0.0.1"/>
  <arg name="broker_port" default="1883"/>
  <arg name="link_dir" default="$(env HOME)/.ros/rescue_link"/>  <!-- <agent>_outbox.db and <agent>_inbox.db -->
  <arg name="reconnect_max" default="5.0"/>  <!-- s, longest wait between connection attempts -->
  <group ns="$(arg agent)">
    <node pkg="rescue_link" type="team_link" name="team_link" output="screen">
      <rosparam command="load" file="$(find rescue_link)/config/team_link.yaml"/>
      <param name="agent" value="$(arg agent)"/>
      <param name="routes_file" value="$(arg routes_file)"/>
      <rosparam param="peers" subst_value="true">$(arg peers)</rosparam>
      <param name="broker_host" value="$(arg broker_host)"/>
      <param name="broker_port" value="$(arg broker_port)"/>
      <param name="reconnect_max" value="$(arg reconnect_max)"/>
      <param name="outbox" value="$(arg link_dir)/$(arg agent)_outbox.db"/>
      <param name="inbox" value="$(arg link_dir)/$(arg agent)_inbox.db"/>
    </node>
  </group>
</launch>
