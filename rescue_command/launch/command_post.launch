<!-- The command post's GPX ingest server for the responders' wearables (rescue_command/command_post), with its
     mission store. Included by rescue_launch/station.launch in the station's namespace.
     roslaunch rescue_command command_post.launch devices_file:=/etc/rescue/devices.yaml -->
<launch>
  <arg name="team_file" default="$(find rescue_sim)/scenarios/demo.yaml"/>  <!-- its geo_origin places the map -->
  <arg name="database" default="$(env HOME)/.ros/rescue_mission.db"/>
  <arg name="devices_file" default="$(find rescue_command)/config/devices.yaml"/>  <!-- the demo's tokens -->
  <arg name="host" default="127.0.0.1"/>
  <arg name="port" default="8470"/>
  <arg name="export_dir" default=""/>
  <node pkg="rescue_command" type="command_post" name="command_post" output="screen">
    <rosparam command="load" file="$(find rescue_command)/config/command_post.yaml"/>
    <param name="team_file" value="$(arg team_file)"/>
    <param name="database" value="$(arg database)"/>
    <param name="devices_file" value="$(arg devices_file)"/>
    <param name="host" value="$(arg host)"/>
    <param name="port" value="$(arg port)"/>
    <param name="export_dir" value="$(arg export_dir)"/>
  </node>
</launch>
