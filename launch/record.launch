<!-- Records a run (simulated or real) as a rosbag for replay tests. Images are left out unless images:=true.
     roslaunch rescue_launch record.launch bag:=/tmp/run.bag -->
<launch>
  <arg name="bag" default="$(env HOME)/rescue_run.bag"/>
  <arg name="images" default="false"/>
  <!-- Topics to subscribe at once, besides all the others (-a): rosbag record finds topics by asking the master every
       second of ROS time, so under a simulator that waits for it (wait_for_subscribers) it must subscribe those
       without being asked, e.g. "/sim/zerg1/ground_truth /sim/tag_drops". -->
  <arg name="topics" default=""/>
  <!-- The large map messages are left out: their content is saved as files by the mapping nodelets. -->
  <arg name="maps" value="(.*)/elevation_(map|cloud)(.*)|(.*)/octomap_markers|(.*)/sweep_cloud|(.*)/local_costmap"/>
  <arg name="exclude" value="-x '$(arg maps)'" if="$(arg images)"/>
  <arg name="exclude" value="-x '(.*)/image_raw(.*)|$(arg maps)'" unless="$(arg images)"/>
  <node pkg="rosbag" type="record" name="recorder" output="screen" args="-a -O $(arg bag) $(arg exclude) --lz4 $(arg topics)"/>
</launch>
