#!/usr/bin/env python3
"""rostest node: an agent's odometry from a replayed simulator run follows the run's ground truth within bounds.

Parameters: ~agent, ~start [x, y, theta] (its start pose in the scenario), ~duration (s recorded), ~min_samples,
~max_final_error and ~max_rms_error (m)."""
import bisect
import math
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry


def yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class OdometryReplay(unittest.TestCase):
    def test_odometry_follows_ground_truth(self):
        agent = rospy.get_param("~agent")
        sx, sy, sth = rospy.get_param("~start")
        duration = rospy.get_param("~duration")
        odom, truth = [], []
        lock = threading.Lock()
        rospy.Subscriber("/%s/odom" % agent, Odometry, lambda m: odom.append(m), queue_size=2000)
        rospy.Subscriber("/sim/%s/ground_truth" % agent, Odometry, lambda m: truth.append(m), queue_size=2000)
        deadline = time.time() + 100.0
        t_end = None
        while time.time() < deadline:
            with lock:
                if truth and odom:
                    t0 = truth[0].header.stamp.to_sec()
                    if truth[-1].header.stamp.to_sec() - t0 >= duration - 0.1:
                        break
            time.sleep(0.2)
        time.sleep(0.5)
        self.assertTrue(truth and odom, "no odometry (%d) or ground truth (%d) arrived" % (len(odom), len(truth)))
        times = [m.header.stamp.to_sec() for m in truth]
        c, s = math.cos(sth), math.sin(sth)
        errs, var = [], []
        for m in odom:
            t = m.header.stamp.to_sec()
            k = bisect.bisect_left(times, t)
            near = [i for i in (k - 1, k) if 0 <= i < len(times)]
            i = min(near, key=lambda j: abs(times[j] - t))
            if abs(times[i] - t) > 0.011:  # ground truth comes at 50 Hz
                continue
            g = truth[i]
            x, y = m.pose.pose.position.x, m.pose.pose.position.y
            mx, my = sx + c * x - s * y, sy + s * x + c * y
            errs.append(math.hypot(mx - g.pose.pose.position.x, my - g.pose.pose.position.y))
            var.append(m.pose.covariance[0] + m.pose.covariance[7])
        self.assertGreaterEqual(len(errs), rospy.get_param("~min_samples"), "only %d odometry samples matched" % len(errs))
        travelled = sum(math.hypot(b.pose.pose.position.x - a.pose.pose.position.x, b.pose.pose.position.y - a.pose.pose.position.y)
                        for a, b in zip(truth, truth[1:]))
        self.assertGreater(travelled, 2.0, "the agent hardly moved (%.2f m)" % travelled)
        rms = math.sqrt(sum(e * e for e in errs) / len(errs))
        rospy.loginfo("%s replay: %d samples, %.2f m travelled, final error %.3f m, RMS %.3f m", agent, len(errs), travelled, errs[-1], rms)
        self.assertLess(errs[-1], rospy.get_param("~max_final_error"))
        self.assertLess(rms, rospy.get_param("~max_rms_error"))
        self.assertGreater(var[-1], var[len(var) // 4])  # uncertainty grows while dead reckoning


if __name__ == "__main__":
    rospy.init_node("odometry_replay_test")
    rostest.rosrun("rescue_test", "odometry_replay", OdometryReplay)
