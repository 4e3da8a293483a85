<library path="lib/librescue_slam_nodelets">
  <class name="rescue_slam/DeadReckoning" type="rescue_slam::DeadReckoningNodelet" base_class_type="nodelet::Nodelet">
    <description>Kalman dead reckoning (thesis eqs 3.3-3.7): integrates rescue_msgs/Displacement2D on "displacement"
      into nav_msgs/Odometry on "odom" with covariance, and broadcasts odom -> base_link.</description>
  </class>
</library>
