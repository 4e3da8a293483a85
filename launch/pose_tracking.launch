<!-- Pose tracking of one agent in its own namespace: a nodelet manager and the Kalman dead reckoning, which integrates
     the agent's displacement stream into <agent>/odom -> <agent>/base_link.
     roslaunch rescue_launch pose_tracking.launch agent:=zerg1 -->
<launch>
  <arg name="agent" default="zerg1"/>
  <arg name="manager" default="manager"/>
  <group ns="$(arg agent)">
    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="dead_reckoning" args="load rescue_slam/DeadReckoning $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/dead_reckoning.yaml"/>
    </node>
  </group>
</launch>
