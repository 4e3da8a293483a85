#!/usr/bin/env python3
"""rostest node: an agent's odometry from a replayed simulator run follows the run's ground truth within bounds.

Ground truth (50 Hz) is interpolated at each odometry stamp. Besides the absolute bounds the RMS error must be a
stated fraction of what an estimate that never left the start would score over the same stamps, so that an
estimator that does nothing fails.

Parameters: ~agent, ~start [x, y, theta] (its start pose in the scenario), ~duration (s recorded), ~min_samples,
~max_final_error and ~max_rms_error (m), ~max_rms_fraction_of_still (default 1: no such bound)."""
import bisect
import math
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry


def truth_at(times, truth, t, max_gap=0.05):
    """Ground-truth position at t, linear between the neighbouring samples (None outside or across a gap)."""
    k = bisect.bisect_left(times, t)
    if k < len(times) and abs(times[k] - t) < 1e-9:
        p = truth[k].pose.pose.position
        return p.x, p.y
    if k == 0 or k == len(times) or times[k] - times[k - 1] > max_gap:
        return None
    a, b = truth[k - 1].pose.pose.position, truth[k].pose.pose.position
    w = (t - times[k - 1]) / (times[k] - times[k - 1])
    return a.x + w * (b.x - a.x), a.y + w * (b.y - a.y)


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
        errs, still, var = [], [], []
        for m in odom:
            g = truth_at(times, truth, m.header.stamp.to_sec())
            if g is None:
                continue
            x, y = m.pose.pose.position.x, m.pose.pose.position.y
            mx, my = sx + c * x - s * y, sy + s * x + c * y
            errs.append(math.hypot(mx - g[0], my - g[1]))
            still.append(math.hypot(sx - g[0], sy - g[1]))
            var.append(m.pose.covariance[0] + m.pose.covariance[7])
        self.assertGreaterEqual(len(errs), rospy.get_param("~min_samples"), "only %d odometry samples matched" % len(errs))
        travelled = sum(math.hypot(b.pose.pose.position.x - a.pose.pose.position.x, b.pose.pose.position.y - a.pose.pose.position.y)
                        for a, b in zip(truth, truth[1:]))
        self.assertGreater(travelled, 2.0, "the agent hardly moved (%.2f m)" % travelled)
        rms = math.sqrt(sum(e * e for e in errs) / len(errs))
        rms_still = math.sqrt(sum(e * e for e in still) / len(still))
        rospy.loginfo("%s replay: %d samples, %.2f m travelled, final error %.3f m, RMS %.3f m (standing still: %.3f m)",
                      agent, len(errs), travelled, errs[-1], rms, rms_still)
        self.assertLess(errs[-1], rospy.get_param("~max_final_error"))
        self.assertLess(rms, rospy.get_param("~max_rms_error"))
        fraction = rospy.get_param("~max_rms_fraction_of_still", 1.0)
        self.assertLess(rms, fraction * rms_still, "RMS %.3f m against %.3f m for an estimate that never moved" % (rms, rms_still))
        self.assertGreater(var[-1], var[len(var) // 4])  # uncertainty grows while dead reckoning


if __name__ == "__main__":
    rospy.init_node("odometry_replay_test")
    rostest.rosrun("rescue_test", "odometry_replay", OdometryReplay)
