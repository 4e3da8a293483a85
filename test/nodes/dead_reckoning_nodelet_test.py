#!/usr/bin/env python3
"""rostest node: drives the DeadReckoning nodelet with hand-made increments and checks odom, tf and diagnostics."""
import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry

from rescue_msgs.msg import Displacement2D

SIGMA_D = 0.00816  # config/dead_reckoning.yaml


class DeadReckoningNodeletTest(unittest.TestCase):
    def setUp(self):
        self.odom = []
        self.diag = {}
        self.lock = threading.Lock()
        rospy.Subscriber("/zerg1/odom", Odometry, self._on_odom, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self._on_diag, queue_size=10)
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.pub = rospy.Publisher("/zerg1/displacement", Displacement2D, queue_size=100)
        deadline = rospy.Time.now() + rospy.Duration(20)
        while self.pub.get_num_connections() == 0 and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        self.assertGreater(self.pub.get_num_connections(), 0, "the nodelet never subscribed to displacement")

    def _on_odom(self, m):
        with self.lock:
            self.odom.append(m)

    def _on_diag(self, m):
        with self.lock:
            for s in m.status:
                if "dead reckoning" in s.name:
                    self.diag = {kv.key: kv.value for kv in s.values}

    def _send(self, stamp, d, alpha):
        m = Displacement2D()
        m.header.stamp = stamp
        m.agent = "zerg1"
        m.d, m.alpha = d, alpha
        self.pub.publish(m)
        rospy.sleep(0.02)

    def _wait(self, predicate, seconds=10.0):
        deadline = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < deadline:
            with self.lock:
                if predicate():
                    return True
            rospy.sleep(0.05)
        return False

    def test_integrates_and_rejects_bad_input(self):
        t0 = rospy.Time.now()
        for k in range(10):
            self._send(t0 + rospy.Duration(0.1 * (k + 1)), 0.1, 0.0)
            if k == 4:
                self._send(t0 + rospy.Duration(0.1 * (k + 1) + 0.01), float("nan"), 0.0)  # corrupt reading
                self._send(t0, 0.1, 0.0)  # older than the last accepted one
        # A quarter turn on the spot at the end.
        self._send(t0 + rospy.Duration(1.2), 0.0, math.pi / 2)
        self.assertTrue(self._wait(lambda: len(self.odom) >= 11), "got %d odometry messages" % len(self.odom))
        rospy.sleep(0.3)
        with self.lock:
            self.assertEqual(len(self.odom), 11, "bad increments must not produce odometry")
            last = self.odom[-1]
        self.assertEqual(last.header.frame_id, "zerg1/odom")
        self.assertEqual(last.child_frame_id, "zerg1/base_link")
        self.assertAlmostEqual(last.pose.pose.position.x, 1.0, places=9)
        self.assertAlmostEqual(last.pose.pose.position.y, 0.0, places=9)
        yaw = 2.0 * math.atan2(last.pose.pose.orientation.z, last.pose.pose.orientation.w)
        self.assertAlmostEqual(yaw, math.pi / 2, places=9)
        # Distance variance of eq 3.5 summed over 1 m of straight driving.
        self.assertAlmostEqual(last.pose.covariance[0], 1.0 * SIGMA_D ** 2, places=12)

        t = self.tf_buffer.lookup_transform("zerg1/odom", "zerg1/base_link", rospy.Time(0), rospy.Duration(5.0))
        self.assertAlmostEqual(t.transform.translation.x, 1.0, places=9)

        # Diagnostics are published once a second: wait for a snapshot taken after the last increment (an older one
        # may still be in the queue), then check what it counted.
        self.assertTrue(self._wait(lambda: self.diag.get("accepted") == "11", 10.0), str(self.diag))
        with self.lock:
            self.assertEqual(self.diag.get("dropped non-finite"), "1")
            self.assertEqual(self.diag.get("dropped out of order"), "1")


if __name__ == "__main__":
    rospy.init_node("dead_reckoning_nodelet_test")
    rostest.rosrun("rescue_test", "dead_reckoning_nodelet", DeadReckoningNodeletTest)
