// Frame naming of the stack (doc/frames.md): each agent's frames live under its namespace, "<agent>/odom",
// "<agent>/base_link"; the shared "map" frame has no prefix. ROS side (needs roscpp).
#pragma once

#include <string>

#include <ros/node_handle.h>

namespace rescue_common {

// The agent's tf prefix: the private parameter ~tf_prefix if set, else the node's namespace without slashes
// ("/zerg1" -> "zerg1", "/" -> "").
inline std::string tfPrefix(const ros::NodeHandle& private_nh, const std::string& ns) {
  std::string prefix;
  if (private_nh.getParam("tf_prefix", prefix)) return prefix;
  prefix = ns;
  while (!prefix.empty() && prefix.front() == '/') prefix.erase(0, 1);
  while (!prefix.empty() && prefix.back() == '/') prefix.pop_back();
  return prefix;
}

// A frame name with a leading slash is global and loses the slash ("/map" -> "map"); any other gets the prefix.
inline std::string prefixedFrame(const std::string& prefix, const std::string& frame) {
  if (frame.empty()) return frame;
  if (frame.front() == '/') return frame.substr(1);
  if (prefix.empty()) return frame;
  return prefix + "/" + frame;
}

}  // namespace rescue_common
