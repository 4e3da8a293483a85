<!-- Records a run (simulated or real) as a rosbag for replay tests. Images are left out unless images:=true.
     roslaunch rescue_launch record.launch bag:=/tmp/run.bag -->
<launch>
  <arg name="bag" default="$(env HOME)/rescue_run.bag"/>
  <arg name="images" default="false"/>
  <!-- The large map messages are left out: their content is saved as files by the mapping nodelets. -->
  <arg name="maps" value="(.*)/elevation_(map|cloud)(.*)|(.*)/octomap_markers|(.*)/sweep_cloud|(.*)/local_costmap"/>
  <arg name="exclude" value="-x '$(arg maps)'" if="$(arg images)"/>
  <arg name="exclude" value="-x '(.*)/image_raw(.*)|$(arg maps)'" unless="$(arg images)"/>
  <node pkg="rosbag" type="record" name="recorder" output="screen" args="-a -O $(arg bag) $(arg exclude) --lz4"/>
</launch>
