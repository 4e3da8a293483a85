// Conversions between the core's types and rescue_msgs, shared by the rescue_victim nodelets.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>
#include <rescue_msgs/EvidenceFrame.h>
#include <sensor_msgs/CameraInfo.h>

#include "rescue_victim/evidence.h"

namespace rescue_victim {

// REP 103: a camera's optical frame (z ahead, x right, y down) carries the suffix "_optical" or "_optical_frame";
// any other camera frame is a body frame (x ahead, y left, z up). optical <- body.
inline bool isOpticalFrame(const std::string& frame) {
  auto ends = [&](const std::string& s) {
    return frame.size() >= s.size() && frame.compare(frame.size() - s.size(), s.size(), s) == 0;
  };
  return ends("_optical") || ends("_optical_frame");
}
inline Eigen::Matrix3d opticalFromBody() {
  Eigen::Matrix3d r;
  r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return r;
}
inline Eigen::Matrix3d toOptical(const std::string& frame) {
  return isOpticalFrame(frame) ? Eigen::Matrix3d::Identity() : opticalFromBody();
}

// Intrinsics from camera_info (the rectified projection P when given, K otherwise); invalid (fx = 0) when the
// message is unusable or does not match the image size. *why says what is wrong.
inline PinholeCamera cameraFromInfo(const sensor_msgs::CameraInfo& info, int width, int height, std::string* why) {
  PinholeCamera c;
  const bool p = info.P[0] > 0.0 && info.P[5] > 0.0;
  const double fx = p ? info.P[0] : info.K[0], fy = p ? info.P[5] : info.K[4];
  const double cx = p ? info.P[2] : info.K[2], cy = p ? info.P[6] : info.K[5];
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(cx) || !std::isfinite(cy)) {
    if (why) *why = "camera_info has no focal length";
    return c;
  }
  if (static_cast<int>(info.width) != width || static_cast<int>(info.height) != height) {
    if (why)
      *why = "camera_info is for " + std::to_string(info.width) + "x" + std::to_string(info.height) + ", the image " +
             std::to_string(width) + "x" + std::to_string(height);
    return c;
  }
  c.fx = fx, c.fy = fy, c.cx = cx, c.cy = cy, c.width = width, c.height = height;
  return c;
}

inline rescue_msgs::EvidenceFrame toMsg(const Evidence& e, const Eigen::Matrix3d& frame_from_optical) {
  rescue_msgs::EvidenceFrame m;
  m.type = static_cast<uint8_t>(e.type);
  m.u = e.box.x, m.v = e.box.y, m.w = e.box.width, m.h = e.box.height;
  m.pixels = static_cast<uint32_t>(e.pixels);
  const Eigen::Vector3d c = frame_from_optical * e.center;
  m.center.x = c.x(), m.center.y = c.y(), m.center.z = c.z();
  m.u_color = e.box_color.x, m.v_color = e.box_color.y, m.w_color = e.box_color.width, m.h_color = e.box_color.height;
  m.width_m = static_cast<float>(e.width_m), m.height_m = static_cast<float>(e.height_m);
  m.mean_value = static_cast<float>(e.mean_value);
  return m;
}

// frame_from_optical as used for toMsg: the centre comes back in the optical frame; range from it.
inline Evidence fromMsg(const rescue_msgs::EvidenceFrame& m, const Eigen::Matrix3d& frame_from_optical) {
  Evidence e;
  e.type = m.type;
  e.box = cv::Rect(m.u, m.v, m.w, m.h);
  e.pixels = static_cast<int>(m.pixels);
  e.box_color = cv::Rect(m.u_color, m.v_color, m.w_color, m.h_color);
  e.center = frame_from_optical.transpose() * Eigen::Vector3d(m.center.x, m.center.y, m.center.z);
  e.range = e.center.allFinite() ? e.center.norm() : std::numeric_limits<double>::quiet_NaN();
  e.width_m = m.width_m, e.height_m = m.height_m, e.mean_value = m.mean_value;
  return e;
}

}  // namespace rescue_victim
