#!/usr/bin/env python3
"""The monitoring_agent nodelet against two scripted robots (their topo_graph, robot_rfid_position, frontier_tags and
a GotoRfid server each), with stated expected outcomes:

- robot_a stands at T0 of the chain T0..T8 whose only frontier tag is T8 (8 hops > 5): it is sent T1, T2, ..., T8 in
  this order, one step after each ACCOMPLISHED, then GLOBAL_PLAN_TERMINATION;
- robot_b stands at S0 of the chain S0..S7 (frontier S7) and reports FAILURE at S2 (obstructed): S2 leaves the graph,
  no other way exists, so robot_b gets GLOBAL_PLAN_TERMINATION and is never sent beyond S2;
- robot_b then falls silent: after lost_timeout the agent's diagnostics count it lost;
- bad input first: a frontier report whose lists differ in length, a graph with a nameless vertex and a NaN edge:
  dropped and counted in the diagnostics, and everything above still happens.
"""
import sys
import threading
import unittest

import actionlib
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from rescue_msgs.msg import (FrontierTags, GotoRfidAction, GotoRfidResult, MonitorCommand, RfidEdge, RfidGraph,
                             RfidNode, RobotRfidPosition)


class ScriptedRobot:
    def __init__(self, name, tags, frontier, fail_at=None):
        self.name, self.tags, self.frontier, self.fail_at = name, tags, frontier, fail_at
        self.at = tags[0]
        self.goals = []
        self.alive = True
        self.graph_pub = rospy.Publisher("/%s/topo_graph" % name, RfidGraph, queue_size=2, latch=True)
        self.pos_pub = rospy.Publisher("/%s/robot_rfid_position" % name, RobotRfidPosition, queue_size=10)
        self.frontier_pub = rospy.Publisher("/%s/explore/frontier_tags" % name, FrontierTags, queue_size=10)
        self.server = actionlib.SimpleActionServer("/%s/explore/goto_rfid" % name, GotoRfidAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.server.start()

    def execute(self, goal):
        self.goals.append(goal.uid)
        rospy.sleep(0.2)
        if goal.uid == self.fail_at:
            self.server.set_aborted(GotoRfidResult(status=GotoRfidResult.FAILURE, reason="obstructed"))
            return
        self.at = goal.uid
        self.report()
        self.server.set_succeeded(GotoRfidResult(status=GotoRfidResult.ACCOMPLISHED, reason="at " + goal.uid))

    def report(self):
        if not self.alive:
            return
        g = RfidGraph()
        g.header.stamp = rospy.Time.now()
        g.header.frame_id = self.name + "/odom"
        for k, uid in enumerate(self.tags):
            n = RfidNode(uid=uid, type=RfidNode.RFID)
            n.pose.x = float(k)
            g.nodes.append(n)
        for k in range(len(self.tags) - 1):
            e = RfidEdge(agent=self.name, from_uid=self.tags[k], to_uid=self.tags[k + 1], counter=k, kind=RfidEdge.ODOMETRY)
            e.displacement.x = 1.0
            e.covariance = [0.01, 0, 0, 0, 0.01, 0, 0, 0, 1.0]
            g.edges.append(e)
        self.graph_pub.publish(g)
        self.pos_pub.publish(RobotRfidPosition(robot=self.name, uid=self.at))
        self.frontier_pub.publish(FrontierTags(robot=self.name, uids=list(self.tags),
                                               frontier=[uid == self.frontier for uid in self.tags], exhausted=False))


class MonitoringAgentTest(unittest.TestCase):
    def test_orders(self):
        cmds, lost, malformed = [], [0], {}
        lock = threading.Lock()

        def on_cmd(m):
            with lock:
                cmds.append((m.robot, m.type, m.target_uid))

        def on_diag(m):
            for s in m.status:
                if "monitoring agent" in s.name:
                    for kv in s.values:
                        if kv.key == "robots lost":
                            lost[0] = int(kv.value)
                        if kv.key.startswith("malformed"):
                            malformed[kv.key] = int(kv.value)
        rospy.Subscriber("/station/monitor_cmd", MonitorCommand, on_cmd, queue_size=50)
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=10)
        a = ScriptedRobot("robot_a", ["T%d" % k for k in range(9)], "T8")
        b = ScriptedRobot("robot_b", ["S%d" % k for k in range(8)], "S7", fail_at="S2")
        # Bad input from robot_b first.
        bad = RfidGraph()
        bad.header.frame_id = "robot_b/odom"
        bad.nodes.append(RfidNode(uid="", type=RfidNode.RFID))
        e = RfidEdge(agent="robot_b", from_uid="X1", to_uid="X2", counter=99, kind=RfidEdge.ODOMETRY)
        e.displacement.x = float("nan")
        e.covariance = [0.01, 0, 0, 0, 0.01, 0, 0, 0, 1.0]
        bad.edges.append(e)
        rospy.sleep(1.0)  # the agent's subscriptions
        b.graph_pub.publish(bad)
        for _ in range(5):  # not latched: repeated until the agent's subscription has surely connected
            b.frontier_pub.publish(FrontierTags(robot="robot_b", uids=["S1", "S2"], frontier=[True]))
            rospy.sleep(0.2)
        end = rospy.Time.now() + rospy.Duration(40.0)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            for r in (a, b):
                r.report()
            with lock:
                done_a = ("robot_a", MonitorCommand.GLOBAL_PLAN_TERMINATION, "") in cmds
                done_b = ("robot_b", MonitorCommand.GLOBAL_PLAN_TERMINATION, "") in cmds
            if done_a and done_b:
                break
            rospy.sleep(0.5)
        self.assertEqual(a.goals, ["T%d" % k for k in range(1, 9)], "robot_a's steps: %s" % a.goals)
        self.assertTrue(done_a, "robot_a got no GLOBAL_PLAN_TERMINATION: %s" % cmds)
        self.assertEqual(b.goals, ["S1", "S2"], "robot_b's steps: %s" % b.goals)
        self.assertTrue(done_b, "robot_b got no GLOBAL_PLAN_TERMINATION after its failure: %s" % cmds)
        # robot_b falls silent; robot_a keeps reporting.
        b.alive = False
        end = rospy.Time.now() + rospy.Duration(30.0)
        while not rospy.is_shutdown() and rospy.Time.now() < end and lost[0] < 1:
            a.report()
            rospy.sleep(0.5)
        self.assertGreaterEqual(lost[0], 1, "the silent robot was not dropped")
        self.assertGreaterEqual(malformed.get("malformed frontier reports", 0), 1, str(malformed))
        self.assertGreaterEqual(malformed.get("malformed edges dropped", 0), 2, str(malformed))


if __name__ == "__main__":
    rospy.init_node("monitoring_agent_test")
    rostest.rosrun("rescue_test", "monitoring_agent", MonitoringAgentTest, sys.argv)
