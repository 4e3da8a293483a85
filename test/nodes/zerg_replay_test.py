#!/usr/bin/env python3
"""rostest node: the Zerg's odometry from a replayed simulator run follows the run's ground truth within bounds."""
import math
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry


def yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class ZergReplay(unittest.TestCase):
    def test_odometry_follows_ground_truth(self):
        sx, sy, sth = rospy.get_param("~start")
        duration = rospy.get_param("~duration")
        odom, truth = [], []
        lock = threading.Lock()
        rospy.Subscriber("/zerg1/odom", Odometry, lambda m: odom.append(m), queue_size=2000)
        rospy.Subscriber("/sim/zerg1/ground_truth", Odometry, lambda m: truth.append(m), queue_size=2000)
        deadline = time.time() + 100.0
        t_end = None
        while time.time() < deadline:
            with lock:
                if truth and odom:
                    t0 = truth[0].header.stamp.to_sec()
                    if odom[-1].header.stamp.to_sec() - t0 >= duration - 0.2:
                        break
            time.sleep(0.2)
        time.sleep(0.5)
        self.assertTrue(truth and odom, "no odometry (%d) or ground truth (%d) arrived" % (len(odom), len(truth)))
        gt = {round(m.header.stamp.to_sec(), 3): m for m in truth}
        c, s = math.cos(sth), math.sin(sth)
        errs, var = [], []
        for m in odom:
            g = gt.get(round(m.header.stamp.to_sec(), 3))
            if g is None:
                continue
            x, y = m.pose.pose.position.x, m.pose.pose.position.y
            mx, my = sx + c * x - s * y, sy + s * x + c * y
            errs.append(math.hypot(mx - g.pose.pose.position.x, my - g.pose.pose.position.y))
            var.append(m.pose.covariance[0] + m.pose.covariance[7])
        # Encoders at 20 Hz and ground truth at 50 Hz share a stamp every 0.1 s.
        self.assertGreater(len(errs), 0.9 * 10 * duration, "only %d odometry samples matched ground truth" % len(errs))
        travelled = sum(math.hypot(b.pose.pose.position.x - a.pose.pose.position.x, b.pose.pose.position.y - a.pose.pose.position.y)
                        for a, b in zip(truth, truth[1:]))
        self.assertGreater(travelled, 4.0, "the robot hardly moved (%.2f m)" % travelled)
        rms = math.sqrt(sum(e * e for e in errs) / len(errs))
        rospy.loginfo("zerg replay: %d samples, %.2f m travelled, final error %.3f m, RMS %.3f m", len(errs), travelled, errs[-1], rms)
        self.assertLess(errs[-1], rospy.get_param("~max_final_error"))
        self.assertLess(rms, rospy.get_param("~max_rms_error"))
        self.assertGreater(var[-1], var[len(var) // 4])  # uncertainty grows while dead reckoning


if __name__ == "__main__":
    rospy.init_node("zerg_replay_test")
    rostest.rosrun("rescue_test", "zerg_replay", ZergReplay)
