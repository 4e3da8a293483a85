// The topological map's measurements carried as rescue_msgs/RfidGraph edges (agent, counter = the measurement's
// serial; displacement in north-aligned axes), shared by the topo_map and monitoring_agent nodelets.
#pragma once

#include <string>

#include <rescue_msgs/RfidGraph.h>

#include "rescue_explore/topological_map.h"

namespace rescue_explore {

// The map's measurements as RfidGraph edges (agent "<agent>", counter = its serial) and back.
inline TopologicalMap fromGraphMessage(const rescue_msgs::RfidGraph& g, long* refused) {
  TopologicalMap map;
  for (const auto& n : g.nodes) {
    if (n.uid.empty()) {
      ++*refused;  // a vertex without a name: dropped alone
      continue;
    }
    map.addVertex(n.uid, n.type == rescue_msgs::RfidNode::START
                             ? VertexKind::START
                             : (n.type == rescue_msgs::RfidNode::VICTIM ? VertexKind::VICTIM : VertexKind::TAG));
  }
  for (const auto& e : g.edges) {
    EdgeMeasurement m;
    m.from = e.from_uid;
    m.to = e.to_uid;
    m.displacement = Eigen::Vector2d(e.displacement.x, e.displacement.y);
    m.covariance << e.covariance[0], e.covariance[1], e.covariance[3], e.covariance[4];
    try {
      map.addMeasurement(e.agent + "/" + std::to_string(e.counter), m);
    } catch (const std::invalid_argument&) {
      ++*refused;  // not finite, a self-edge or a covariance that is no covariance: dropped alone
    }
  }
  return map;
}

}  // namespace rescue_explore
