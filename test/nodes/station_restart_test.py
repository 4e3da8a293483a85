#!/usr/bin/env python3
"""rostest node of station_restart.test: runs the RFID-SLAM station (rescue_slam/RfidSlamStation, standalone) itself
so that it can kill it. Two agents of arena_team.yaml read tags A1, A2 (zerg1) and A1 (responder1: a loop through
the shared tag); the station's optimised graph is recorded; the station is killed with SIGKILL and started again on
the same mission store: its graph must come back with the same vertices at the same poses (1e-6 m) before any new
edge, the edges delivered again (as a latched topic would after a restart) must not add vertices, and a new edge
must."""
import math
import os
import signal
import subprocess
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose2D
from rescue_msgs.msg import RfidEdge, RfidGraph


def edge(agent, from_uid, to_uid, t_from, t_to, x, y, theta):
    e = RfidEdge(agent=agent, from_uid=from_uid, to_uid=to_uid, kind=RfidEdge.ODOMETRY)
    e.displacement = Pose2D(x=x, y=y, theta=theta)
    e.covariance = [0.02, 0, 0, 0, 0.02, 0, 0, 0, 0.01]
    e.t_from, e.t_to = rospy.Time(t_from), rospy.Time(t_to)
    return e


class StationRestart(unittest.TestCase):
    def start_station(self):
        return subprocess.Popen(["rosrun", "nodelet", "nodelet", "standalone", "rescue_slam/RfidSlamStation",
                                 "__name:=rfid_slam_station", "__ns:=/station"])

    def wait_graph(self, cond, timeout=30.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            with self.lock:
                if self.graphs and cond(self.graphs[-1]):
                    return self.graphs[-1]
            time.sleep(0.1)
        with self.lock:
            return self.graphs[-1] if self.graphs else None

    @staticmethod
    def poses(g):
        """{uid: [(x, y, theta), ...]} (a tag read by two agents is a vertex of each)."""
        out = {}
        for v in g.nodes:
            out.setdefault(v.uid, []).append((v.pose.x, v.pose.y, v.pose.theta))
        return {k: sorted(v) for k, v in out.items()}

    def test_a_killed_station_carries_on_from_the_store(self):
        self.lock = threading.Lock()
        self.graphs = []

        def keep(m):
            with self.lock:
                self.graphs.append(m)
        # Latched, like the agents' edge estimators: a restarted station receives the last edge again.
        pubs = {a: rospy.Publisher("/%s/rfid/edges" % a, RfidEdge, queue_size=10, latch=True)
                for a in ("zerg1", "responder1")}
        first = [edge("zerg1", "start/zerg1", "A1", 1.0, 10.0, 2.0, 0.1, 0.05),
                 edge("responder1", "start/responder1", "A1", 1.0, 12.0, 1.2, 0.3, 0.0),
                 edge("zerg1", "A1", "A2", 10.0, 20.0, 1.5, -0.1, 0.0)]
        station = self.start_station()
        try:
            rospy.Subscriber("/station/rfid_graph", RfidGraph, keep)
            deadline = time.time() + 30
            while time.time() < deadline and any(p.get_num_connections() == 0 for p in pubs.values()):
                time.sleep(0.1)
            for e in first:
                pubs[e.agent].publish(e)
                time.sleep(0.3)
            before = self.wait_graph(lambda g: sum(1 for v in g.nodes if not v.uid.startswith("start/")) == 3)
            self.assertIsNotNone(before, "the station published no graph")
            want = self.poses(before)
            self.assertEqual(sorted((k, len(v)) for k, v in want.items() if not k.startswith("start/")),
                             [("A1", 2), ("A2", 1)], want)
            station.send_signal(signal.SIGKILL)
            station.wait(10)
            with self.lock:
                self.graphs.clear()
            station = self.start_station()
            # The restarted station's first graph comes from the store (the re-solve), before any new edge; the
            # latched last edges arrive again and must change nothing.
            after = self.wait_graph(lambda g: len(g.nodes) == len(before.nodes))
            self.assertIsNotNone(after, "the restarted station published no graph")
            got = self.poses(after)
            self.assertEqual(set(got), set(want))
            for k in want:
                for p, q in zip(got[k], want[k]):
                    for a, b in zip(p, q):
                        self.assertLess(abs(a - b), 1e-6, "%s moved: %s -> %s" % (k, want[k], got[k]))
            for e in first:  # delivered again, as after a reconnection
                pubs[e.agent].publish(e)
            time.sleep(2.0)
            with self.lock:
                self.assertEqual(len(self.graphs[-1].nodes), len(before.nodes), "an edge delivered again was added")
            pubs["responder1"].publish(edge("responder1", "A1", "A3", 12.0, 30.0, 2.0, 0.0, 0.0))
            grown = self.wait_graph(lambda g: len(g.nodes) == len(before.nodes) + 1)
            self.assertEqual(len(grown.nodes), len(before.nodes) + 1, "a new edge after the restart was not taken")
            self.assertTrue(all(math.isfinite(v.pose.x) for v in grown.nodes))
        finally:
            if station.poll() is None:
                station.send_signal(signal.SIGINT)
                try:
                    station.wait(10)
                except subprocess.TimeoutExpired:
                    station.kill()


if __name__ == "__main__":
    rospy.init_node("station_restart_test")
    rostest.rosrun("rescue_test", "station_restart", StationRestart)
    os._exit(0)
