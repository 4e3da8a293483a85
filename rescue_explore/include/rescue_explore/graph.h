// An undirected graph with edge lengths over named vertices (RFID tags, robot starts, victims), and Dijkstra's
// shortest paths on it: the common ground of the topological map (thesis 6.3) and the multi-robot planners (6.4).
// ROS-free: the standard library only.
#pragma once

#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

namespace rescue_explore {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Neighbour {
  int vertex;
  double length;  // m
};

// Shortest paths from one source: distance to every vertex (infinite if unreachable) and, for each vertex, the next
// vertex on its way back to the source.
struct ShortestPaths {
  int source = -1;
  std::vector<double> distance;
  std::vector<int> toward_source;  // -1 at the source and at unreachable vertices

  // The vertices from `from` to the source, both included; empty if the source cannot be reached.
  std::vector<int> pathToSource(int from) const;
};

class WeightedGraph {
 public:
  // The index of the vertex `id`, added if new.
  int addVertex(const std::string& id);
  // -1 if unknown.
  int index(const std::string& id) const;
  const std::string& id(int vertex) const { return ids_.at(vertex); }
  int size() const { return static_cast<int>(ids_.size()); }

  // Adds or replaces the undirected edge a-b. A length must be finite and >= 0; self-loops are refused.
  void setEdge(int a, int b, double length);
  void removeVertexEdges(int vertex);
  // 0 for a == b, infinity where there is no edge.
  double edgeLength(int a, int b) const;
  const std::vector<Neighbour>& neighbours(int vertex) const { return adjacency_.at(vertex); }
  int edgeCount() const;

  ShortestPaths dijkstra(int source) const;

 private:
  std::vector<std::string> ids_;
  std::unordered_map<std::string, int> index_;
  std::vector<std::vector<Neighbour>> adjacency_;
};

}  // namespace rescue_explore
