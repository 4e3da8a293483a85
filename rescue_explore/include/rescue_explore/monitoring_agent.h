// The monitoring agent (thesis 6.4.3, SPEC.md §5.6): the optional central layer at the station. Robots report the
// tag they are at (S_L; each change of tag adds the traversed edge) and which tags still border unexplored space
// (U, the frontier tags). Every `period` it measures each robot's hop distance to U; robots farther than
// `hop_threshold` (a local minimum: everything near them is explored) get a conflict-free joint plan over the tag
// graph (multi_robot_planning.h) and are sent tag by tag (GOTO_RFID). ACCOMPLISHED sends the next tag or, at the
// end, GLOBAL_PLAN_TERMINATION (the robot explores locally again); FAILURE removes the tag and re-plans that robot;
// a robot silent for `lost_timeout` is dropped, one stuck on a step for `step_timeout` goes back to local
// exploration. Without the agent (or its radio) the robots simply keep exploring locally.
// ROS-free: the standard library and Eigen (through the topological map).
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "rescue_explore/multi_robot_planning.h"
#include "rescue_explore/topological_map.h"

namespace rescue_explore {

struct MonitoringOptions {
  PlannerOptions planner;       // solver (sequential GA), its 1 s budget
  double period = 30.0;         // s between evaluations
  int hop_threshold = 5;        // hops: a robot farther than this from every frontier tag is in a local minimum
  double lost_timeout = 60.0;   // s without a report before a robot is dropped
  double step_timeout = 60.0;   // s for one step of a plan before the robot is sent back to local exploration
  double default_length = 1.0;  // m, length of a traversed edge the topological map does not hold (tag spacing)
};

struct MonitorOrder {
  enum Type { GOTO_RFID, STOP, GLOBAL_PLAN_TERMINATION } type = GOTO_RFID;
  std::string robot;
  std::string uid;     // GOTO_RFID: the tag to go to
  std::string reason;  // why (for logs and the report)
};

struct MonitoringStats {
  int evaluations = 0;        // periodic evaluations run
  int plans = 0;              // joint plans issued
  int robots_planned = 0;     // robots sent out, summed over the plans
  int conflicts = 0;          // conflicts left in the issued plans (summed)
  int accomplished = 0;       // steps reported ACCOMPLISHED
  int failures = 0;           // steps reported FAILURE (tags removed)
  int timeouts = 0;           // steps that took longer than step_timeout
  int lost = 0;               // robots dropped as silent
  int terminations = 0;       // GLOBAL_PLAN_TERMINATION sent
  double last_cost = 0.0;     // c(P) of the last plan, m
  double last_solve_s = 0.0;  // wall time of the last solve
};

class MonitoringAgent {
 public:
  explicit MonitoringAgent(const MonitoringOptions& options);

  // A robot reports the tag it is at (t: report time, s). A change of tag adds the edge between the two.
  void robotAt(const std::string& robot, const std::string& uid, double t);
  // The merged topological map: its edges (lengths |D_ij|) join the graph; tags removed by a FAILURE stay out.
  void setMap(const TopologicalMap& map);
  // Whether a tag still borders unexplored space (reported by the robots that pass it).
  void setFrontier(const std::string& uid, bool frontier);
  // A robot that found no frontier left on its local grid is in a local minimum whatever its hop distance.
  void setExhausted(const std::string& robot, bool exhausted);
  // A robot's report on its current step. Returns the orders it causes.
  std::vector<MonitorOrder> taskStatus(const std::string& robot, const std::string& uid, bool accomplished, double t);
  // The periodic work: lost robots, step timeouts, and every `period` an evaluation and maybe a joint plan.
  std::vector<MonitorOrder> update(double t);

  // Hops from a robot's tag to the nearest frontier tag (-1: unknown robot or no frontier reachable).
  int hopsToFrontier(const std::string& robot) const;
  bool onGlobalTask(const std::string& robot) const { return tasks_.count(robot) != 0; }
  // The remaining tag sequence of each robot on a global task (its current tag first).
  std::map<std::string, std::vector<std::string>> activePlans() const;
  const std::set<std::string>& frontierTags() const { return frontier_; }
  const MonitoringStats& stats() const { return stats_; }
  const WeightedGraph& graph() const { return graph_; }
  std::vector<std::string> robots() const;

 private:
  struct RobotState {
    std::string at;  // current tag ("" before the first report)
    double heard = 0.0;
    double released = -1e300;  // when its last global task ended: it explores locally for one period
    bool exhausted = false;
  };
  struct Task {
    std::vector<std::string> plan;  // tags from the robot's tag at planning time to its goal
    size_t next = 1;                // index of the tag the robot is sent to
    double sent = 0.0;
  };
  void addEdge(const std::string& a, const std::string& b, double length);
  std::vector<int> hopsFromFrontier() const;  // multi-source BFS over the graph, -1 unreachable
  std::vector<MonitorOrder> planFor(const std::vector<std::string>& robots, double t, const std::string& why);
  std::vector<MonitorOrder> sendNext(const std::string& robot, double t);
  MonitorOrder terminate(const std::string& robot, double t, const std::string& reason);

  MonitoringOptions o_;
  WeightedGraph graph_;
  std::set<std::string> removed_;  // tags reported unobservable
  std::set<std::string> frontier_;
  std::map<std::string, RobotState> robots_;
  std::map<std::string, Task> tasks_;
  MonitoringStats stats_;
  double last_evaluation_ = -1e300;
};

}  // namespace rescue_explore
