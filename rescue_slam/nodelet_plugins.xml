<library path="lib/librescue_slam_nodelets">
  <class name="rescue_slam/DeadReckoning" type="rescue_slam::DeadReckoningNodelet" base_class_type="nodelet::Nodelet">
    <description>Kalman dead reckoning (thesis eqs 3.3-3.7): integrates rescue_msgs/Displacement2D on "displacement"
      into nav_msgs/Odometry on "odom" with covariance, and broadcasts odom -> base_link.</description>
  </class>
  <class name="rescue_slam/OdometryIncrements" type="rescue_slam::OdometryIncrementsNodelet" base_class_type="nodelet::Nodelet">
    <description>A generic robot's odometry (nav_msgs/Odometry on "odom_in") as rescue_msgs/Displacement2D increments
      on "displacement", for the scan matcher, dead reckoning and the RFID edge estimator.</description>
  </class>
  <class name="rescue_slam/SensorRelay" type="rescue_slam::SensorRelayNodelet" base_class_type="nodelet::Nodelet">
    <description>A generic robot's laser ("scan_in"), IMU ("imu_in") and tag reads ("rfid_in") on the stack's topics
      with their frames under the agent's prefix, leaving the robot's own tf tree alone.</description>
  </class>
  <class name="rescue_slam/WheelOdometry" type="rescue_slam::WheelOdometryNodelet" base_class_type="nodelet::Nodelet">
    <description>Zerg wheel odometry: mean travel of the four wheels (rescue_msgs/WheelEncoders on "wheel_encoders")
      and the IMU yaw increment ("imu/data") into rescue_msgs/Displacement2D on "displacement".</description>
  </class>
  <class name="rescue_slam/Pdr" type="rescue_slam::PdrNodelet" base_class_type="nodelet::Nodelet">
    <description>Pedestrian dead reckoning: steps detected in the body-worn IMU's acceleration ("imu/data") become
      rescue_msgs/Displacement2D with absolute heading on "displacement".</description>
  </class>
  <class name="rescue_slam/ScanMatcher" type="rescue_slam::ScanMatcherNodelet" base_class_type="nodelet::Nodelet">
    <description>Incremental grid scan matcher (thesis 3.2.2): sensor_msgs/LaserScan on "scan" matched against a
      local map of recent keyframes, fused with the odometry increments on "displacement" (eqs 3.8-3.9); publishes
      nav_msgs/Odometry on "odom", odom -> base_link, and the fused increments on "scan_matcher/displacement".</description>
  </class>
  <class name="rescue_slam/VisualOdometry" type="rescue_slam::VisualOdometryNodelet" base_class_type="nodelet::Nodelet">
    <description>Visual odometry of a tracked robot (thesis 3.4): KLT over the side camera ("camera_side/image_raw"),
      rotation filter, tile-coding motion classifier, IMU yaw ("imu/data"); publishes rescue_msgs/VisualOdometry on
      "visual_odometry" and rescue_msgs/Displacement2D on "displacement".</description>
  </class>
  <class name="rescue_slam/RfidEdgeEstimator" type="rescue_slam::RfidEdgeEstimatorNodelet" base_class_type="nodelet::Nodelet">
    <description>RFID edge estimation on every agent (thesis 4.3, SPEC 3.6): integrates "displacement" between tag
      reads ("rfid/detections") and publishes one rescue_msgs/RfidEdge per new tag on "rfid/edges", the first from
      start/&lt;agent&gt;.</description>
  </class>
  <class name="rescue_slam/RfidSlamStation" type="rescue_slam::RfidSlamStationNodelet" base_class_type="nodelet::Nodelet">
    <description>The RFID-SLAM station (thesis 4.3): joint graph of all agents' edges, optimised on each edge;
      publishes rescue_msgs/RfidGraph, markers with covariance ellipses, corrected nav_msgs/Path per agent and
      map -> &lt;agent&gt;/odom.</description>
  </class>
  <class name="rescue_slam/DrfidAgent" type="rescue_slam::DrfidAgentNodelet" base_class_type="nodelet::Nodelet">
    <description>DRFID-SLAM on one agent (thesis 4.4, Algorithm 2): on each edge ("rfid/edges") reads the tag just
      reached ("rfid/read"), merges by (from, managing tag, counter), writes it back ("rfid/write"); publishes the
      agent's union graph on "drfid/graph".</description>
  </class>
</library>
