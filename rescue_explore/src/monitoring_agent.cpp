#include "rescue_explore/monitoring_agent.h"

#include <algorithm>
#include <deque>
#include <stdexcept>

namespace rescue_explore {

MonitoringAgent::MonitoringAgent(const MonitoringOptions& options) : o_(options) {
  if (!(o_.period > 0.0) || !(o_.lost_timeout > 0.0) || !(o_.step_timeout > 0.0))
    throw std::invalid_argument("MonitoringOptions: period, lost_timeout and step_timeout must be positive");
  if (o_.hop_threshold < 0) throw std::invalid_argument("MonitoringOptions: hop_threshold must be >= 0");
  if (!(o_.default_length > 0.0)) throw std::invalid_argument("MonitoringOptions: default_length must be positive");
}

void MonitoringAgent::addEdge(const std::string& a, const std::string& b, double length) {
  if (a == b || removed_.count(a) || removed_.count(b)) return;
  graph_.setEdge(graph_.addVertex(a), graph_.addVertex(b), length);
}

void MonitoringAgent::robotAt(const std::string& robot, const std::string& uid, double t) {
  if (robot.empty() || uid.empty()) return;
  RobotState& r = robots_[robot];
  r.heard = std::max(r.heard, t);
  if (removed_.count(uid)) return;
  graph_.addVertex(uid);
  if (!r.at.empty() && r.at != uid) {
    const int a = graph_.index(r.at), b = graph_.index(uid);
    if (a >= 0 && !(graph_.edgeLength(a, b) < kInfinity)) addEdge(r.at, uid, o_.default_length);
  }
  r.at = uid;
}

void MonitoringAgent::setMap(const TopologicalMap& map) {
  // Tags only: an edge to a START vertex is no way a robot can be sent (two starts are joined by a straight line
  // through whatever lies between them).
  for (const auto& e : map.edges()) {
    const auto a = map.vertices().find(e.from), b = map.vertices().find(e.to);
    if ((a != map.vertices().end() && a->second != VertexKind::TAG) ||
        (b != map.vertices().end() && b->second != VertexKind::TAG))
      continue;
    addEdge(e.from, e.to, std::max(e.displacement.norm(), 1e-3));
  }
}

void MonitoringAgent::setFrontier(const std::string& uid, bool frontier) {
  if (frontier && !removed_.count(uid)) {
    graph_.addVertex(uid);
    frontier_.insert(uid);
  } else {
    frontier_.erase(uid);
  }
}

void MonitoringAgent::setExhausted(const std::string& robot, bool exhausted) {
  auto it = robots_.find(robot);
  if (it != robots_.end()) it->second.exhausted = exhausted;
}

std::vector<int> MonitoringAgent::hopsFromFrontier() const {
  std::vector<int> hops(graph_.size(), -1);
  std::deque<int> queue;
  for (const auto& uid : frontier_) {
    const int v = graph_.index(uid);
    if (v >= 0) hops[v] = 0, queue.push_back(v);
  }
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    for (const auto& n : graph_.neighbours(v))
      if (hops[n.vertex] < 0) hops[n.vertex] = hops[v] + 1, queue.push_back(n.vertex);
  }
  return hops;
}

int MonitoringAgent::hopsToFrontier(const std::string& robot) const {
  const auto it = robots_.find(robot);
  if (it == robots_.end() || it->second.at.empty()) return -1;
  const int v = graph_.index(it->second.at);
  return v < 0 ? -1 : hopsFromFrontier()[v];
}

std::vector<std::string> MonitoringAgent::robots() const {
  std::vector<std::string> out;
  for (const auto& [name, r] : robots_) out.push_back(name);
  return out;
}

std::map<std::string, std::vector<std::string>> MonitoringAgent::activePlans() const {
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& [robot, task] : tasks_)
    out[robot] = std::vector<std::string>(task.plan.begin() + static_cast<long>(task.next - 1), task.plan.end());
  return out;
}

std::vector<MonitorOrder> MonitoringAgent::sendNext(const std::string& robot, double t) {
  auto it = tasks_.find(robot);
  if (it == tasks_.end()) return {};
  Task& task = it->second;
  if (task.next >= task.plan.size()) return {terminate(robot, t, "plan done: explore locally")};
  task.sent = t;
  return {{MonitorOrder::GOTO_RFID, robot, task.plan[task.next],
           "step " + std::to_string(task.next) + " of " + std::to_string(task.plan.size() - 1)}};
}

MonitorOrder MonitoringAgent::terminate(const std::string& robot, double t, const std::string& reason) {
  tasks_.erase(robot);
  auto r = robots_.find(robot);
  if (r != robots_.end()) r->second.released = t;
  ++stats_.terminations;
  return {MonitorOrder::GLOBAL_PLAN_TERMINATION, robot, "", reason};
}

std::vector<MonitorOrder> MonitoringAgent::planFor(const std::vector<std::string>& robots, double t,
                                                   const std::string& why) {
  std::vector<MonitorOrder> orders;
  // Goals: the frontier tags no robot on a global task is heading for. Starts must be distinct: a robot whose tag
  // another planned robot holds waits for the next evaluation.
  std::set<std::string> taken;
  for (const auto& [robot, task] : tasks_) taken.insert(task.plan.back());
  PlanningProblem problem;
  std::vector<std::string> planned;
  std::set<int> starts;
  for (const auto& robot : robots) {
    const int v = graph_.index(robots_.at(robot).at);
    if (v < 0 || !starts.insert(v).second) continue;
    problem.starts.push_back(v);
    planned.push_back(robot);
  }
  for (const auto& uid : frontier_) {
    const int v = graph_.index(uid);
    if (v >= 0 && !taken.count(uid) && !starts.count(v)) problem.goals.push_back(v);
  }
  if (problem.starts.empty() || problem.goals.empty()) return orders;
  PlannerOptions po = o_.planner;
  po.seed += static_cast<uint32_t>(stats_.evaluations);
  const MultiRobotPlanner planner(graph_, po);
  const PlanningResult result = planner.plan(problem);
  stats_.last_solve_s = result.time_s;
  if (result.evaluation.deadlock()) return orders;  // no deadlock-free plan: the robots go on locally
  int sent = 0;
  for (size_t i = 0; i < planned.size(); ++i) {
    if (result.goal[i] < 0 || result.plans[i].size() < 2) continue;
    Task task;
    for (int v : result.plans[i]) task.plan.push_back(graph_.id(v));
    // Waiting steps (the same tag twice) are kept apart by the robots' local priorities: drop them.
    task.plan.erase(std::unique(task.plan.begin(), task.plan.end()), task.plan.end());
    if (task.plan.size() < 2) continue;
    tasks_[planned[i]] = task;
    auto o = sendNext(planned[i], t);
    for (auto& order : o) order.reason = why + "; " + order.reason;
    orders.insert(orders.end(), o.begin(), o.end());
    ++sent;
  }
  if (sent > 0) {
    ++stats_.plans;
    stats_.robots_planned += sent;
    stats_.conflicts += result.evaluation.conflicts;
    stats_.last_cost = result.evaluation.cost;
  }
  return orders;
}

std::vector<MonitorOrder> MonitoringAgent::taskStatus(const std::string& robot, const std::string& uid,
                                                      bool accomplished, double t) {
  auto r = robots_.find(robot);
  if (r != robots_.end()) r->second.heard = std::max(r->second.heard, t);
  auto it = tasks_.find(robot);
  if (it == tasks_.end() || it->second.plan[it->second.next] != uid) return {};  // not the step we sent
  if (accomplished) {
    ++stats_.accomplished;
    robotAt(robot, uid, t);
    ++it->second.next;
    return sendNext(robot, t);
  }
  // FAILURE: the tag is unobservable or the way to it obstructed: it leaves the graph, the robot is re-planned.
  ++stats_.failures;
  const int v = graph_.index(uid);
  if (v >= 0) graph_.removeVertexEdges(v);
  removed_.insert(uid);
  frontier_.erase(uid);
  tasks_.erase(it);
  auto orders = planFor({robot}, t, "re-plan after a failure at " + uid);
  if (!tasks_.count(robot)) orders.push_back(terminate(robot, t, "no plan after the failure: explore locally"));
  return orders;
}

std::vector<MonitorOrder> MonitoringAgent::update(double t) {
  std::vector<MonitorOrder> orders;
  for (auto it = robots_.begin(); it != robots_.end();) {
    if (t - it->second.heard > o_.lost_timeout) {
      ++stats_.lost;
      tasks_.erase(it->first);
      it = robots_.erase(it);
    } else {
      ++it;
    }
  }
  std::vector<std::string> stuck;
  for (const auto& [robot, task] : tasks_)
    if (t - task.sent > o_.step_timeout) stuck.push_back(robot);
  for (const auto& robot : stuck) {
    ++stats_.timeouts;
    orders.push_back(terminate(robot, t, "step timed out: explore locally"));
  }
  if (t - last_evaluation_ < o_.period) return orders;
  last_evaluation_ = t;
  ++stats_.evaluations;
  const std::vector<int> hops = hopsFromFrontier();
  std::vector<std::string> far;
  for (const auto& [robot, r] : robots_) {
    if (tasks_.count(robot) || r.at.empty() || t - r.released < o_.period) continue;
    const int v = graph_.index(r.at);
    if (v < 0) continue;
    // A robot no frontier can be reached from is left alone: the planner could not send it anywhere either.
    if (hops[v] > o_.hop_threshold || (r.exhausted && hops[v] != 0)) far.push_back(robot);
  }
  if (far.empty()) return orders;
  auto planned = planFor(far, t, "more than " + std::to_string(o_.hop_threshold) + " hops from a frontier");
  orders.insert(orders.end(), planned.begin(), planned.end());
  return orders;
}

}  // namespace rescue_explore
