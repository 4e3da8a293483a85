#include "rescue_explore/graph.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>

namespace rescue_explore {

std::vector<int> ShortestPaths::pathToSource(int from) const {
  std::vector<int> path;
  if (from < 0 || from >= static_cast<int>(distance.size()) || !std::isfinite(distance[from])) return path;
  for (int v = from; v != -1; v = toward_source[v]) path.push_back(v);
  return path;
}

int WeightedGraph::addVertex(const std::string& id) {
  const auto it = index_.find(id);
  if (it != index_.end()) return it->second;
  const int v = size();
  ids_.push_back(id);
  index_.emplace(id, v);
  adjacency_.emplace_back();
  return v;
}

int WeightedGraph::index(const std::string& id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

void WeightedGraph::setEdge(int a, int b, double length) {
  if (a < 0 || b < 0 || a >= size() || b >= size()) throw std::out_of_range("WeightedGraph::setEdge: no such vertex");
  if (a == b) throw std::invalid_argument("WeightedGraph::setEdge: a self-loop at " + ids_[a]);
  if (!std::isfinite(length) || length < 0.0)
    throw std::invalid_argument("WeightedGraph::setEdge: length " + std::to_string(length) + " of " + ids_[a] + "-" +
                                ids_[b]);
  auto set = [length](std::vector<Neighbour>& list, int other) {
    for (auto& n : list)
      if (n.vertex == other) {
        n.length = length;
        return;
      }
    list.push_back({other, length});
  };
  set(adjacency_[a], b);
  set(adjacency_[b], a);
}

void WeightedGraph::removeVertexEdges(int vertex) {
  for (const auto& n : adjacency_.at(vertex)) {
    auto& other = adjacency_[n.vertex];
    other.erase(std::remove_if(other.begin(), other.end(), [vertex](const Neighbour& m) { return m.vertex == vertex; }),
                other.end());
  }
  adjacency_[vertex].clear();
}

double WeightedGraph::edgeLength(int a, int b) const {
  if (a == b) return 0.0;
  for (const auto& n : adjacency_.at(a))
    if (n.vertex == b) return n.length;
  return kInfinity;
}

int WeightedGraph::edgeCount() const {
  size_t twice = 0;
  for (const auto& list : adjacency_) twice += list.size();
  return static_cast<int>(twice / 2);
}

ShortestPaths WeightedGraph::dijkstra(int source) const {
  ShortestPaths sp;
  sp.source = source;
  sp.distance.assign(size(), kInfinity);
  sp.toward_source.assign(size(), -1);
  if (source < 0 || source >= size()) return sp;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  sp.distance[source] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > sp.distance[v]) continue;
    for (const auto& n : adjacency_[v]) {
      const double nd = d + n.length;
      if (nd < sp.distance[n.vertex]) {
        sp.distance[n.vertex] = nd;
        sp.toward_source[n.vertex] = v;
        open.push({nd, n.vertex});
      }
    }
  }
  return sp;
}

}  // namespace rescue_explore
