#!/usr/bin/env python3
"""GotoRfid on an exploring Zerg (runs after explore_sim in explore_sim.test, on the same robot).

Expected outcomes, each asserted:
- a tag the robot's topological map does not hold: the action is aborted at once with FAILURE and a reason naming it;
- a tag of its map 1.5-6 m away: SUCCEEDED with ACCOMPLISHED, the robot within global_goal_tolerance + 0.3 m of it,
  and the explorer back to local exploration (a FRONTIER target) afterwards;
- lost radio mid-plan: a goal whose client (the station) vanishes right after sending is still driven to its end by
  the robot, which then explores locally again on its own.
"""
import math
import sys
import time
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from rescue_msgs.msg import ExplorationTarget, GotoRfidAction, GotoRfidGoal, GotoRfidResult, RfidGraph, RfidNode


class ExploreGoto(unittest.TestCase):
    def setUp(self):
        self.graph = None
        self.targets = []
        rospy.Subscriber("/zerg1/topo_graph", RfidGraph, self.on_graph, queue_size=2)
        rospy.Subscriber("/zerg1/explore/target", ExplorationTarget,
                         lambda m: self.targets.append((rospy.Time.now().to_sec(), m.type)), queue_size=20)
        self.tf = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.tf)
        wall_end = time.monotonic() + 60.0
        while rospy.Time.now().is_zero() and time.monotonic() < wall_end:  # the simulator's /clock first
            time.sleep(0.1)

    def on_graph(self, m):
        self.graph = m

    def pose(self):
        t = self.tf.lookup_transform("zerg1/odom", "zerg1/base_link", rospy.Time(0), rospy.Duration(5.0))
        return t.transform.translation.x, t.transform.translation.y

    def wait(self, cond, timeout):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while not rospy.is_shutdown() and rospy.Time.now() < end and not cond():
            rospy.sleep(0.2)
        return cond()

    def tags(self):
        return {n.uid: (n.pose.x, n.pose.y) for n in (self.graph.nodes if self.graph else [])
                if n.type == RfidNode.RFID and math.isfinite(n.pose.x)}

    def pick_tag(self, exclude=()):
        x, y = self.pose()
        near = sorted((math.hypot(px - x, py - y), uid, (px, py)) for uid, (px, py) in self.tags().items()
                      if uid not in exclude and 1.5 <= math.hypot(px - x, py - y) <= 6.0)
        return near[0] if near else None

    def test_goto_rfid(self):
        tolerance = rospy.get_param("~goal_tolerance", 0.5)
        self.assertTrue(self.wait(lambda: len(self.tags()) >= 3, 60.0),
                        "the topological map holds %d tags" % len(self.tags()))
        client = actionlib.SimpleActionClient("/zerg1/explore/goto_rfid", GotoRfidAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(20.0)), "no explore/goto_rfid server")

        # 1. An unknown tag: aborted with a reason.
        client.send_goal(GotoRfidGoal(uid="E0070000DEADBEEF"))
        self.assertTrue(client.wait_for_result(rospy.Duration(10.0)))
        self.assertEqual(client.get_state(), actionlib.GoalStatus.ABORTED)
        r = client.get_result()
        self.assertEqual(r.status, GotoRfidResult.FAILURE)
        self.assertIn("E0070000DEADBEEF", r.reason)
        self.assertIn("not in the topological map", r.reason)

        # 2. A known tag: accomplished, then back to local exploration.
        pick = self.pick_tag()
        self.assertIsNotNone(pick, "no tag 1.5-6 m away among %d" % len(self.tags()))
        dist, uid, (gx, gy) = pick
        rospy.loginfo("explore_goto: to tag %s %.1f m away", uid, dist)
        client.send_goal(GotoRfidGoal(uid=uid))
        self.assertTrue(client.wait_for_result(rospy.Duration(90.0)), "tag %s not reached in 90 s" % uid)
        r = client.get_result()
        self.assertEqual(client.get_state(), actionlib.GoalStatus.SUCCEEDED, r.reason if r else "")
        self.assertEqual(r.status, GotoRfidResult.ACCOMPLISHED)
        x, y = self.pose()
        self.assertLess(math.hypot(gx - x, gy - y), tolerance + 0.3)
        done = rospy.Time.now().to_sec()
        self.assertTrue(self.wait(lambda: any(t > done + 0.5 and k == ExplorationTarget.FRONTIER
                                              for t, k in self.targets), 20.0), "not exploring again")

        # 3. Lost radio mid-plan: the client goes away right after its goal; the robot finishes and explores again.
        # The robot explores on after case 2: wait until a second tag is 1.5-6 m away (in CI once none was at the
        # very moment of asking); the first tag itself serves once the robot has left it.
        self.wait(lambda: self.pick_tag(exclude=(uid,)) is not None, 30.0)
        pick = self.pick_tag(exclude=(uid,)) or self.pick_tag()
        self.assertIsNotNone(pick, "no tag 1.5-6 m away among %d after 30 s" % len(self.tags()))
        _, uid2, (gx2, gy2) = pick
        lost = actionlib.SimpleActionClient("/zerg1/explore/goto_rfid", GotoRfidAction)
        self.assertTrue(lost.wait_for_server(rospy.Duration(10.0)))
        lost.send_goal(GotoRfidGoal(uid=uid2))
        sent = rospy.Time.now().to_sec()
        lost.stop_tracking_goal()
        del lost
        self.assertTrue(self.wait(lambda: any(t > sent + 0.5 and k == ExplorationTarget.RFID for t, k in self.targets),
                                  10.0), "the robot did not take the task")

        def reached():
            x, y = self.pose()
            return math.hypot(gx2 - x, gy2 - y) < tolerance + 0.3
        self.assertTrue(self.wait(reached, 90.0), "the robot did not reach %s without its station" % uid2)
        at = rospy.Time.now().to_sec()
        self.assertTrue(self.wait(lambda: any(t > at + 0.5 and k == ExplorationTarget.FRONTIER for t, k in self.targets),
                                  20.0), "not exploring again after the station vanished")


if __name__ == "__main__":
    rospy.init_node("explore_goto_test")
    rostest.rosrun("rescue_test", "explore_goto", ExploreGoto, sys.argv)
