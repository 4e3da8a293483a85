// Loads a node's private parameters into its options struct through the struct's ParameterSet
// (rescue_common/parameters.h): every key checked for type and range, unknown keys refused with the nearest valid
// name. A nodelet calls it first in onInit; a ParameterError stops the nodelet from loading (the manager logs
// "Failed to initialize nodelet ...: <every bad key>"), since a typo in a config must not pass silently. ROS side.
#pragma once

#include <map>
#include <set>
#include <string>

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "rescue_common/parameters.h"

namespace rescue_common {

// Keys any node's private namespace may hold besides its options: read by ROS itself or by our helpers
// (tf_prefix: rescue_common::tfPrefix; diagnostic_period: diagnostic_updater).
const std::set<std::string>& rosCommonKeys();

ParameterValue fromXmlRpc(const XmlRpc::XmlRpcValue& v);

// Every parameter directly below the node handle's namespace (a sub-namespace counts as one key of its own).
std::map<std::string, ParameterValue> privateParameters(const ros::NodeHandle& pnh);

template <class Options>
Options loadParameters(const ros::NodeHandle& pnh, const ParameterSet<Options>& set,
                       const Options& defaults = Options()) {
  return set.apply(privateParameters(pnh), defaults, rosCommonKeys());
}

}  // namespace rescue_common
