<!-- Any ROS robot with nav_msgs/Odometry and a sensor_msgs/LaserScan (optionally an IMU and an RFID reader) joins
     the stack: its sensors are relayed into the agent's frames (rescue_slam/SensorRelay: "laser" -> <agent>/laser;
     the robot's own tf tree, its driver's odom -> base_link, stays as it is), its odometry becomes increments
     (rescue_slam/OdometryIncrements), and on them run the scan matcher (-> <agent>/odom, <agent>/odom ->
     <agent>/base_link), RFID edge estimation (rfid/edges for the station), the local grid, optionally DRFID and
     exploration. The sensor mounts come from the robot's URDF (urdf:=, root link base_link, loaded under the
     agent's prefix by rescue_description) or, without one, from laser_pose (and imu_pose / rfid_pose).
     doc/generic_robot.md is the tutorial.
       roslaunch rescue_launch generic_robot.launch agent:=robot1 odom_topic:=/odom scan_topic:=/scan urdf:=$HOME/robot.urdf
       roslaunch rescue_launch generic_robot.launch agent:=robot1 odom_topic:=/odom scan_topic:=/scan bag:=$HOME/run.bag -->
<launch>
  <arg name="agent" default="robot1"/>
  <!-- The robot's odometry: required (a generic robot without odometry is refused: roslaunch says this arg is unset). -->
  <arg name="odom_topic"/>
  <arg name="scan_topic" default="/scan"/>
  <arg name="imu_topic" default=""/>    <!-- sensor_msgs/Imu with an absolute heading (gyro + compass); empty: none -->
  <arg name="rfid_topic" default=""/>   <!-- rescue_msgs/RfidDetection of its reader; empty: none (no RFID-SLAM edges) -->
  <arg name="urdf" default=""/>         <!-- its URDF (root base_link); empty: the static poses below -->
  <arg name="calibration" default=""/>  <!-- measured mounts over the URDF's (rescue_description) -->
  <arg name="laser_frame" default="laser"/>  <!-- the scans' frame (without a URDF: the child of laser_pose) -->
  <arg name="laser_pose" default="0 0 0 0 0 0"/>  <!-- x y z yaw pitch roll of the laser in base_link (m, rad) -->
  <arg name="imu_pose" default="0 0 0 0 0 0"/>
  <arg name="rfid_pose" default="0 0 0 0 0 0"/>
  <!-- A recorded run instead of the robot: played with its clock (use_sim_time), every topic as recorded. -->
  <arg name="bag" default=""/>
  <arg name="rate" default="1.0"/>
  <arg name="mapping" default="true"/>
  <arg name="drfid" default="false"/>    <!-- needs the reader's rfid/read and rfid/write services -->
  <arg name="explore" default="false"/>  <!-- drives the robot on cmd_vel; needs mapping and a deploy_tag service for tags -->
  <arg name="check" default="true"/>
  <arg name="agents_file" default=""/>
  <arg name="manager" default="manager"/>

  <param if="$(eval bag != '')" name="use_sim_time" value="true"/>
  <node if="$(eval bag != '')" pkg="rosbag" type="play" name="$(arg agent)_player" args="--clock -d 2 -r $(arg rate) $(arg bag)" required="true"/>

  <include if="$(eval urdf != '')" file="$(find rescue_description)/launch/description.launch">
    <arg name="agent" value="$(arg agent)"/>
    <arg name="robot" value="generic"/>
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="calibration" value="$(arg calibration)"/>
  </include>
  <group if="$(eval urdf == '')" ns="$(arg agent)">
    <node pkg="tf2_ros" type="static_transform_publisher" name="laser_mount" args="$(arg laser_pose) $(arg agent)/base_link $(arg agent)/$(arg laser_frame)"/>
    <node if="$(eval imu_topic != '')" pkg="tf2_ros" type="static_transform_publisher" name="imu_mount" args="$(arg imu_pose) $(arg agent)/base_link $(arg agent)/imu"/>
    <node if="$(eval rfid_topic != '')" pkg="tf2_ros" type="static_transform_publisher" name="rfid_mount" args="$(arg rfid_pose) $(arg agent)/base_link $(arg agent)/rfid_antenna"/>
  </group>

  <node if="$(arg check)" ns="$(arg agent)" pkg="rescue_launch" type="bringup_check" name="bringup_check" output="screen">
    <param name="agent" value="$(arg agent)"/>
    <param name="role" value="generic"/>
  </node>
  <group ns="$(arg agent)">
    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="sensor_relay" args="load rescue_slam/SensorRelay $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/sensor_relay.yaml"/>
      <param name="imu" value="$(eval imu_topic != '')"/>
      <param name="rfid" value="$(eval rfid_topic != '')"/>
      <param name="default_frame_scan" value="$(arg laser_frame)"/>
      <remap from="scan_in" to="$(arg scan_topic)"/>
      <remap if="$(eval imu_topic != '')" from="imu_in" to="$(arg imu_topic)"/>
      <remap if="$(eval rfid_topic != '')" from="rfid_in" to="$(arg rfid_topic)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="odometry_increments" args="load rescue_slam/OdometryIncrements $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/odometry_increments.yaml"/>
      <remap from="odom_in" to="$(arg odom_topic)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="scan_matcher" args="load rescue_slam/ScanMatcher $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/scan_matcher.yaml"/>
      <param name="absolute_heading" value="$(eval imu_topic != '')"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="rfid_edge_estimator" args="load rescue_slam/RfidEdgeEstimator $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/rfid_edge_estimator.yaml"/>
      <remap from="displacement" to="scan_matcher/displacement"/>
    </node>
    <node if="$(arg mapping)" pkg="nodelet" type="nodelet" name="local_grid" args="load rescue_mapping/LocalGrid $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_mapping)/config/local_grid.yaml"/>
    </node>
    <node if="$(arg explore)" pkg="nodelet" type="nodelet" name="local_explorer" args="load rescue_explore/LocalExplorer $(arg manager)" output="screen">
      <rosparam command="load" file="$(find rescue_explore)/config/local_explorer.yaml"/>
    </node>
    <node if="$(arg drfid)" pkg="nodelet" type="nodelet" name="drfid_agent" args="standalone rescue_slam/DrfidAgent" output="screen">
      <rosparam command="load" file="$(find rescue_slam)/config/drfid_agent.yaml"/>
      <param if="$(eval agents_file != '')" name="team_file" value="$(arg agents_file)"/>
    </node>
  </group>
</launch>
