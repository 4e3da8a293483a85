<!-- The simulator: a scenario's agents publish their sensors on the real drivers' topics, ground truth under /sim.
     roslaunch rescue_launch sim.launch scenario:=$(rospack find rescue_sim)/scenarios/demo.yaml realtime_factor:=1 -->
<launch>
  <arg name="scenario" default="$(find rescue_sim)/scenarios/demo.yaml"/>
  <arg name="realtime_factor" default="1.0"/>
  <arg name="publish_images" default="true"/>
  <arg name="shutdown_when_finished" default="false"/>
  <!-- The run ends with the simulator (its manager required); false when another node ends it (the demo's radio gate,
       which first lets the team link deliver what the mission queued). -->
  <arg name="required" default="$(arg shutdown_when_finished)"/>
  <!-- Agents without a pose tracker yet get odom -> base_link from ground truth, so that rviz can place their sensors. -->
  <arg name="truth_odom_agents" default="[]"/>
  <!-- Static map -> <agent>/odom at each start pose; off when an RFID-SLAM station publishes these transforms. -->
  <arg name="publish_start_transforms" default="true"/>
  <!-- Agents whose devices are emulated (rescue_drivers): their device topics, cmd_vel, lurker_cmd and tag services
       move under /<agent>/device/, between the simulator and the emulators; e.g. "[zerg1]". -->
  <arg name="device_agents" default="[]"/>
  <!-- Paced by its consumers (rescue_sim's ~pace): never more than a lead ahead of the nodes that report on
       /sim/pace, so that a loaded machine slows the run down instead of changing its results; wait_for names the
       nodes to hear from before the first step. -->
  <arg name="pace" default="false"/>
  <arg name="wait_for" default="[]"/>
  <!-- Wall s to wait for those nodes before the first step, and that a consumer may hold a paced simulator before
       it is no longer waited for (a test on a loaded machine trades liveness for repeatable results: longer). -->
  <arg name="first_wait" default="10.0"/>
  <arg name="pace_timeout" default="2.0"/>
  <!-- Topics that need a subscriber before the first step, e.g. a recorder's "[/sim/zerg1/ground_truth]". -->
  <arg name="wait_for_subscribers" default="[]"/>
  <param name="use_sim_time" value="true"/>
  <!-- Where the stack's nodes report their progress (rescue_common/ros_pace.h): set only in a paced simulation. -->
  <param if="$(arg pace)" name="/pace_topic" value="/sim/pace"/>
  <group ns="sim">
    <node pkg="nodelet" type="nodelet" name="manager" args="manager" output="screen" required="$(arg required)"/>
    <node pkg="nodelet" type="nodelet" name="simulator" args="load rescue_sim/Simulator manager" output="screen">
      <rosparam command="load" file="$(find rescue_sim)/config/simulator.yaml"/>
      <param name="scenario" value="$(arg scenario)"/>
      <param name="realtime_factor" value="$(arg realtime_factor)"/>
      <param name="publish_images" value="$(arg publish_images)"/>
      <param name="shutdown_when_finished" value="$(arg shutdown_when_finished)"/>
      <param name="publish_start_transforms" value="$(arg publish_start_transforms)"/>
      <rosparam param="truth_odom_agents" subst_value="true">$(arg truth_odom_agents)</rosparam>
      <rosparam param="device_agents" subst_value="true">$(arg device_agents)</rosparam>
      <param name="pace" value="$(arg pace)"/>
      <param name="first_wait" value="$(arg first_wait)"/>
      <param name="pace_timeout" value="$(arg pace_timeout)"/>
      <rosparam param="wait_for" subst_value="true">$(arg wait_for)</rosparam>
      <rosparam param="wait_for_subscribers" subst_value="true">$(arg wait_for_subscribers)</rosparam>
    </node>
  </group>
</launch>
