<!-- Tele-operation of one robot from a joypad (rescue_drivers Joy + Teleop): hold the dead-man button to drive;
     cmd_vel (and lurker_cmd for a Lurker) go to the robot's MCU driver, or to rescue_sim's agent.
     roslaunch rescue_launch teleop.launch agent:=zerg1 device:=/dev/input/js0
     roslaunch rescue_launch teleop.launch agent:=lurker1 lurker:=true -->
<launch>
  <arg name="agent" default="zerg1"/>
  <arg name="device" default="/dev/input/js0"/>
  <arg name="lurker" default="false"/>
  <group ns="$(arg agent)">
    <node pkg="nodelet" type="nodelet" name="teleop_manager" args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="joy" args="load rescue_drivers/Joy teleop_manager" output="screen">
      <rosparam command="load" file="$(find rescue_drivers)/config/joy.yaml"/>
      <param name="device" value="$(arg device)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="teleop" args="load rescue_drivers/Teleop teleop_manager" output="screen">
      <rosparam command="load" file="$(find rescue_drivers)/config/teleop.yaml"/>
      <param name="lurker" value="$(arg lurker)"/>
    </node>
  </group>
</launch>
