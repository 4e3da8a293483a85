// Conversions between the cores' planar poses and ROS messages, shared by the nodelets. ROS side.
#pragma once

#include <string>

#include <Eigen/Core>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

namespace rescue_common {

// The quaternion of a rotation about z by yaw (rad).
inline geometry_msgs::Quaternion yawQuaternion(double yaw) {
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, yaw);
  return tf2::toMsg(q);
}

// (x, y, yaw) of a pose; yaw by tf2::getYaw.
inline Eigen::Vector3d planarPose(const geometry_msgs::Pose& p) {
  return Eigen::Vector3d(p.position.x, p.position.y, tf2::getYaw(p.orientation));
}

// nav_msgs/Odometry of a planar pose (x, y, yaw) with its 3x3 covariance placed in the 6x6 pose covariance; the
// unobserved z, roll and pitch get a large variance.
inline nav_msgs::OdometryPtr toOdometry(const ros::Time& stamp, const std::string& frame, const std::string& child,
                                        const Eigen::Vector3d& pose, const Eigen::Matrix3d& c) {
  nav_msgs::OdometryPtr odom(new nav_msgs::Odometry);
  odom->header.stamp = stamp;
  odom->header.frame_id = frame;
  odom->child_frame_id = child;
  odom->pose.pose.position.x = pose.x();
  odom->pose.pose.position.y = pose.y();
  odom->pose.pose.orientation = yawQuaternion(pose.z());
  const int idx[3] = {0, 1, 5};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) odom->pose.covariance[idx[i] * 6 + idx[j]] = c(i, j);
  for (int k : {2, 3, 4}) odom->pose.covariance[k * 6 + k] = 1e6;
  return odom;
}

// The transform header.frame_id -> child_frame_id that an odometry message describes.
inline geometry_msgs::TransformStamped toTransform(const nav_msgs::Odometry& odom) {
  geometry_msgs::TransformStamped t;
  t.header = odom.header;
  t.child_frame_id = odom.child_frame_id;
  t.transform.translation.x = odom.pose.pose.position.x;
  t.transform.translation.y = odom.pose.pose.position.y;
  t.transform.translation.z = odom.pose.pose.position.z;
  t.transform.rotation = odom.pose.pose.orientation;
  return t;
}

}  // namespace rescue_common
