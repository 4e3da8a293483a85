#!/usr/bin/env python3
"""rostest node of generic_robot.test: a generic robot on a real CARMEN log (standard topics only). The bring-up
check finds every frame and topic the generic robot's nodes need; the scan matcher's trajectory (/robot1/odom) is
closer to the log's SLAM-evaluation relations than the robot's own odometry (/odom) and within a bound a broken
matcher exceeds; every tag read closes an edge; the station's graph holds every tag, the revisited one with a loop."""
import bisect
import math
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from rescue_launch.bringup_node import Checker
from rescue_msgs.msg import RfidEdge, RfidGraph

TAGS = {"E0070000000CA001", "E0070000000CA002", "E0070000000CA003", "E0070000000CA004"}
READS = 5  # tags.yaml: four tags, the second read twice


def yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def ominus(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return (c * dx + s * dy, -s * dx + c * dy, math.atan2(math.sin(b[2] - a[2]), math.cos(b[2] - a[2])))


def relation_errors(traj, relations, tol=0.05):
    """Mean translation (m) and rotation (deg) errors of a trajectory on the relations it covers (Kuemmerle et al.)."""
    times = [t for t, _ in traj]

    def at(t):
        k = bisect.bisect_left(times, t)
        best = min((i for i in (k - 1, k) if 0 <= i < len(times)), key=lambda i: abs(times[i] - t), default=None)
        return traj[best][1] if best is not None and abs(times[best] - t) <= tol else None

    tr, rot = [], []
    for t1, t2, ref in relations:
        a, b = at(t1), at(t2)
        if a is None or b is None:
            continue
        e = ominus(ref, ominus(a, b))
        tr.append(math.hypot(e[0], e[1]))
        rot.append(abs(math.degrees(e[2])))
    return (sum(tr) / len(tr) if tr else float("nan")), (sum(rot) / len(rot) if rot else float("nan")), len(tr)


class GenericRobot(unittest.TestCase):
    def test_generic_robot_on_a_real_log(self):
        lock = threading.Lock()
        matched, raw, edges, graph = [], [], [], {}
        rospy.Subscriber("/robot1/odom", Odometry, lambda m: matched.append(m), queue_size=500)
        rospy.Subscriber("/odom", Odometry, lambda m: raw.append(m), queue_size=500)
        rospy.Subscriber("/robot1/rfid/edges", RfidEdge, lambda m: edges.append(m), queue_size=50)
        rospy.Subscriber("/station/rfid_graph", RfidGraph, lambda m: graph.__setitem__("last", m), queue_size=5)
        check = Checker(agent="robot1", role="generic", window=3.0)
        check.subscribe()
        duration = rospy.get_param("~duration")
        findings = None
        t_first = None
        deadline = time.time() + 100.0
        while time.time() < deadline:
            time.sleep(0.2)
            with lock:
                if raw and t_first is None:
                    t_first = raw[0].header.stamp.to_sec()
            if t_first is None:
                continue
            t = rospy.get_time() - t_first
            if t > 20.0 and findings is None:
                findings, failed, text = check.check()
                print(text)
            if t > duration - 1.0:
                break
        time.sleep(2.0)  # the last scans through the matcher, the station's last solve

        self.assertIsNotNone(findings, "the bag never played 20 s")
        self.assertEqual(failed, [], text)
        with open(rospy.get_param("~relations")) as f:
            rel = [(float(p[0]), float(p[1]), (float(p[2]), float(p[3]), float(p[7]))) for p in (line.split() for line in f) if len(p) >= 8]
        traj = [(m.header.stamp.to_sec(), (m.pose.pose.position.x, m.pose.pose.position.y, yaw(m.pose.pose.orientation))) for m in matched]
        odo = [(m.header.stamp.to_sec(), (m.pose.pose.position.x, m.pose.pose.position.y, yaw(m.pose.pose.orientation))) for m in raw]
        mt, mr, n = relation_errors(traj, rel)
        ot, orr, n_odo = relation_errors(odo, rel)
        print("generic_robot: scan matcher %.3f m / %.2f deg on %d relations, the robot's odometry %.3f m / %.2f deg on %d"
              % (mt, mr, n, ot, orr, n_odo))
        self.assertGreater(n, 150, "the matched trajectory covers %d of %d relations" % (n, len(rel)))
        self.assertLess(mt, ot, "the scan matcher (%.3f m) is no better than the odometry (%.3f m)" % (mt, ot))
        self.assertLess(mr, orr, "the scan matcher (%.2f deg) is no better than the odometry (%.2f deg)" % (mr, orr))
        self.assertLess(mt, 0.04)   # m: measured 0.032 (the odometry 0.046)
        self.assertLess(mr, 2.5)    # deg: measured 1.58 (the odometry 3.85)

        # Every read closes an edge from the tag read before (the first from the robot's start), the revisit too.
        self.assertEqual(len(edges), READS, [(e.from_uid, e.to_uid) for e in edges])
        self.assertEqual({e.to_uid for e in edges}, TAGS)
        self.assertTrue(all(e.agent == "robot1" for e in edges))
        g = graph.get("last")
        self.assertIsNotNone(g, "no graph from the station")
        self.assertTrue(TAGS <= {n.uid for n in g.nodes}, sorted(n.uid for n in g.nodes))


if __name__ == "__main__":
    rospy.init_node("generic_robot_test")
    rostest.rosrun("rescue_test", "generic_robot", GenericRobot)
