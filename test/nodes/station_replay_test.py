#!/usr/bin/env python3
"""rostest node: after a replayed run, the station's graph must hold both agents' chains joined by loop edges, and
its corrected trajectories must follow ground truth: no agent's worse than its own odometry by more than
~max_worsening (m), and the responder's better than its dead reckoning by at least ~min_improvement_responder1 (m)."""
import bisect
import math
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry, Path

from rescue_msgs.msg import RfidEdge, RfidGraph

AGENTS = {"zerg1": (0.5, 0.6, 0.0), "responder1": (3.4, 1.0, 3.14159)}


def rms_against(truth, poses):
    times = [t for t, _, _ in truth]
    errs = []
    for t, x, y in poses:
        k = bisect.bisect_left(times, t)
        near = [i for i in (k - 1, k) if 0 <= i < len(times)]
        if not near:
            continue
        i = min(near, key=lambda j: abs(times[j] - t))
        if abs(times[i] - t) > 0.05:
            continue
        errs.append(math.hypot(x - truth[i][1], y - truth[i][2]))
    return math.sqrt(sum(e * e for e in errs) / len(errs)) if errs else float("nan"), len(errs)


class StationReplay(unittest.TestCase):
    def test_graph_and_corrected_paths(self):
        lock = threading.Lock()
        state = {"graph": None, "paths": {}, "truth": {a: [] for a in AGENTS}, "odom": {a: [] for a in AGENTS}}

        def on_graph(m):
            with lock:
                state["graph"] = m

        def on_path(agent, m):
            with lock:
                state["paths"][agent] = [(p.header.stamp.to_sec(), p.pose.position.x, p.pose.position.y) for p in m.poses]

        def on_truth(agent, m):
            with lock:
                state["truth"][agent].append((m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y))

        def on_odom(agent, m):
            sx, sy, st = AGENTS[agent]
            x, y = m.pose.pose.position.x, m.pose.pose.position.y
            with lock:
                state["odom"][agent].append((m.header.stamp.to_sec(), sx + math.cos(st) * x - math.sin(st) * y,
                                             sy + math.sin(st) * x + math.cos(st) * y))

        rospy.Subscriber("/station/rfid_graph", RfidGraph, on_graph, queue_size=5)
        for a in AGENTS:
            rospy.Subscriber("/station/%s/corrected_path" % a, Path, lambda m, a=a: on_path(a, m), queue_size=5)
            rospy.Subscriber("/sim/%s/ground_truth" % a, Odometry, lambda m, a=a: on_truth(a, m), queue_size=2000)
            rospy.Subscriber("/%s/odom" % a, Odometry, lambda m, a=a: on_odom(a, m), queue_size=2000)
        duration = rospy.get_param("~duration")
        deadline = time.time() + 130.0
        while time.time() < deadline:
            with lock:
                tr = state["truth"]["zerg1"]
                if tr and tr[-1][0] - tr[0][0] >= duration - 0.1:
                    break
            time.sleep(0.2)
        time.sleep(3.0)  # the station's last path update (every 2 s)
        with lock:
            g, paths, truth, odom = state["graph"], dict(state["paths"]), state["truth"], state["odom"]
        self.assertIsNotNone(g, "no RFID graph from the station")
        uids = {n.uid for n in g.nodes}
        for a in AGENTS:
            self.assertIn("start/" + a, uids)
        loops = [e for e in g.edges if e.kind == RfidEdge.LOOP]
        self.assertGreaterEqual(len(loops), rospy.get_param("~min_loop_edges"), "loop edges: %d" % len(loops))
        self.assertTrue(g.corrected)
        for a in AGENTS:
            self.assertIn(a, paths, "no corrected path for %s" % a)
            after, n = rms_against(truth[a], paths[a])
            before, _ = rms_against(truth[a], [p for p in odom[a] if p[0] <= paths[a][-1][0]])
            rospy.loginfo("%s: odometry RMS %.3f m, corrected RMS %.3f m (%d samples)", a, before, after, n)
            self.assertGreaterEqual(n, 8)  # the responder's odometry comes per step (about 2 Hz)
            self.assertLess(after, rospy.get_param("~max_corrected_rms_" + a), a)
            self.assertLessEqual(after, before + rospy.get_param("~max_worsening"),
                                 "RFID-SLAM made %s worse: %.3f m against its odometry's %.3f m" % (a, after, before))
            if a == "responder1":
                self.assertLess(after, before - rospy.get_param("~min_improvement_responder1"),
                                "the correction must help the responder's PDR: %.3f m against %.3f m" % (after, before))
        # A subscriber that comes late (a team-link bridge restarted, a station started late) gets each agent's whole
        # chain from its start, in order: the chain the station holds.
        for a in AGENTS:
            late, late_lock = [], threading.Lock()
            sub = rospy.Subscriber("/%s/rfid/edges" % a, RfidEdge,
                                   lambda m: (late_lock.acquire(), late.append(m), late_lock.release()), queue_size=1000)
            held = [(e.from_uid, e.to_uid) for e in g.edges if e.kind == RfidEdge.ODOMETRY and e.agent == a]
            deadline = time.time() + 10.0
            while time.time() < deadline:
                with late_lock:
                    if len(late) >= len(held):
                        break
                time.sleep(0.1)
            sub.unregister()
            with late_lock:
                chain = [(e.from_uid, e.to_uid) for e in late]
            self.assertGreater(len(held), 0)
            self.assertEqual(chain, held, "%s's late subscriber got another chain than the station holds" % a)
            self.assertEqual(chain[0][0], "start/" + a)


if __name__ == "__main__":
    rospy.init_node("station_replay_test")
    rostest.rosrun("rescue_test", "station_replay", StationReplay)
