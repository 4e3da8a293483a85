<!-- A simulated responder's wearable posting its PDR track and tag reads to the command post
     (rescue_command/wearable_feed), in the responder's namespace.
     roslaunch rescue_command wearable_feed.launch agent:=responder1 token:=... -->
<launch>
  <arg name="agent" default="responder1"/>
  <arg name="token"/>
  <arg name="team_file" default="$(find rescue_sim)/scenarios/demo.yaml"/>
  <arg name="server" default="http://127.0.0.1:8470"/>
  <arg name="queue" default="$(env HOME)/.ros/$(arg agent)_wearable_queue.db"/>
  <arg name="reports_file" default=""/>  <!-- YAML {<agent>: [{after | near, kind, ...}]} (wearable_feed) -->
  <group ns="$(arg agent)">
    <node pkg="rescue_command" type="wearable_feed" name="wearable_feed" output="screen">
      <rosparam command="load" file="$(find rescue_command)/config/wearable_feed.yaml"/>
      <param name="reports_file" value="$(arg reports_file)"/>
      <param name="agent" value="$(arg agent)"/>
      <param name="token" value="$(arg token)"/>
      <param name="device" value="vest-$(arg agent)"/>
      <param name="server" value="$(arg server)"/>
      <param name="queue" value="$(arg queue)"/>
      <param name="team_file" value="$(arg team_file)"/>
    </node>
  </group>
</launch>
