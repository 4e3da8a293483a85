#!/usr/bin/env python3
"""A manual map alignment at the RFID-SLAM station (station_replay.test: the arena bag replayed into the stack, as
for station_replay; rostest starts the launch afresh for each test, and the player waits for a subscriber of the
ground truth, so this node subscribes to it too). Asserted: MapAlignment moves the responder's START vertex exactly where the operator put it and
re-optimises (the responder's corrected path moves with it, by less than the shift where tags it shares with the
Zerg hold it back), the Zerg's start stays; an alignment of an unknown agent is refused and counted. The graph
before correction (rfid_graph_markers_uncorrected) has a vertex per graph node, the responder's at its dead-reckoned
place, which the alignment moves too."""
import math
import sys
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry, Path
from rescue_msgs.msg import MapAlignment, RfidGraph, RfidNode
from visualization_msgs.msg import MarkerArray


class StationAlignment(unittest.TestCase):
    def setUp(self):
        self.graph, self.path, self.diag = None, None, {}
        rospy.Subscriber("/station/rfid_graph", RfidGraph, lambda m: setattr(self, "graph", m), queue_size=2)
        rospy.Subscriber("/station/responder1/corrected_path", Path, lambda m: setattr(self, "path", m), queue_size=2)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=20)
        self.before = None
        rospy.Subscriber("/station/rfid_graph_markers_uncorrected", MarkerArray, lambda m: setattr(self, "before", m),
                         queue_size=2)
        self.pub = rospy.Publisher("/station/map_alignment", MapAlignment, queue_size=5)
        # The player starts once every topic of the bag has a subscriber.
        self.truth = [rospy.Subscriber("/sim/%s/ground_truth" % a, Odometry, lambda m: None, queue_size=1)
                      for a in ("zerg1", "responder1")]

    def on_diag(self, m):
        for s in m.status:
            if s.name.endswith("rfid slam"):
                self.diag = {kv.key: kv.value for kv in s.values}

    def wait(self, cond, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end and not rospy.is_shutdown() and not cond():
            time.sleep(0.1)
        return cond()

    def start(self, agent):
        for n in self.graph.nodes:
            if n.type == RfidNode.START and n.uid == "start/" + agent:
                return n.pose.x, n.pose.y, n.pose.theta
        return None

    def test_manual_alignment(self):
        # The responder's tags shared with the Zerg: wait until the graph holds loop edges (the whole replay).
        self.assertTrue(self.wait(lambda: self.graph and self.path and self.start("responder1") and
                                  sum(1 for e in self.graph.edges if e.kind == e.LOOP) >= 2, 90.0),
                        "graph %s, path %s" % (self.graph is not None, self.path is not None))
        self.assertTrue(self.wait(lambda: self.pub.get_num_connections() > 0, 10.0))
        r0, z0 = self.start("responder1"), self.start("zerg1")

        def vertices():
            for mk in (self.before.markers if self.before else []):
                if mk.ns == "rfid_vertices_uncorrected":
                    return [(p.x, p.y) for p in mk.points]
            return []
        self.assertTrue(self.wait(lambda: len(vertices()) == len(self.graph.nodes), 10.0),
                        "%d uncorrected vertices for %d nodes" % (len(vertices()), len(self.graph.nodes)))
        i = [k for k, n in enumerate(self.graph.nodes) if n.uid == "start/responder1"][0]
        self.assertAlmostEqual(vertices()[i][0], r0[0], places=3)  # a start is where the team file put it
        p0 = self.path.poses[-1].pose.position
        m = MapAlignment(robot="responder1", manual=True)
        m.map_from_robot.x, m.map_from_robot.y, m.map_from_robot.theta = r0[0] + 1.0, r0[1], r0[2]
        self.pub.publish(m)
        self.assertTrue(self.wait(lambda: abs(self.start("responder1")[0] - (r0[0] + 1.0)) < 1e-6, 10.0),
                        "the start did not move: %s" % (self.start("responder1"),))
        self.assertEqual(self.start("zerg1"), z0)
        self.assertTrue(self.wait(lambda: len(vertices()) > i and abs(vertices()[i][0] - (r0[0] + 1.0)) < 1e-3, 10.0),
                        "the uncorrected graph did not follow the alignment")

        def moved():
            p = self.path.poses[-1].pose.position
            return p.x - p0.x > 0.05
        self.assertTrue(self.wait(moved, 10.0), "the corrected path did not follow")
        p = self.path.poses[-1].pose.position
        self.assertLess(math.hypot(p.x - p0.x, p.y - p0.y), 1.0 + 1e-3)
        n = int(self.diag.get("manual alignments refused", "0"))
        self.pub.publish(MapAlignment(robot="nobody", manual=True))
        self.assertTrue(self.wait(lambda: int(self.diag.get("manual alignments refused", "0")) > n, 5.0), self.diag)


if __name__ == "__main__":
    rospy.init_node("station_alignment_test")
    rostest.rosrun("rescue_test", "station_replay_then_alignment", StationAlignment, sys.argv)
