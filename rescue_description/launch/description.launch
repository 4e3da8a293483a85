<!-- One agent's robot description and its robot_state_publisher: base_link -> every sensor (tf_static), the movable
     joints (the Lurker's flippers and laser tilt) from <agent>/joint_states (tf), frames prefixed with the agent's
     namespace (REP 105 per agent). Included by zerg.launch, lurker.launch and pedestrian.launch; the simulator
     places its sensors from the same <agent>/robot_description.
     roslaunch rescue_description description.launch agent:=zerg1 robot:=zerg calibration:=$HOME/zerg1_mounts.yaml -->
<launch>
  <arg name="agent"/>
  <arg name="robot" default=""/>  <!-- zerg, lurker or responder: rescue_description/urdf/<robot>.urdf (or urdf:=) -->
  <arg name="urdf" default=""/>  <!-- a URDF of your own instead (generic robots), root link base_link -->
  <arg name="calibration" default=""/>  <!-- measured mounts (config/calibration_example.yaml); empty: nominal -->
  <arg name="publish_frequency" default="20.0"/>  <!-- Hz, the movable joints' transforms -->
  <group ns="$(arg agent)">
    <param if="$(eval urdf == '')" name="robot_description"
           command="$(find rescue_description)/scripts/robot_description --robot $(arg robot) --calibration '$(arg calibration)'"/>
    <param unless="$(eval urdf == '')" name="robot_description"
           command="$(find rescue_description)/scripts/robot_description --urdf '$(arg urdf)' --calibration '$(arg calibration)'"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" output="screen">
      <param name="tf_prefix" value="$(arg agent)"/>
      <param name="publish_frequency" value="$(arg publish_frequency)"/>
    </node>
  </group>
</launch>
