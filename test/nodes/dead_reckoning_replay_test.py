#!/usr/bin/env python3
"""rostest node: the odometry of a replayed circle drive matches the bag's ground truth at every stamp."""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry


class DeadReckoningReplayTest(unittest.TestCase):
    def test_matches_ground_truth(self):
        expected = rospy.get_param("~expected_messages")
        odom, truth = {}, {}
        lock = threading.Lock()

        def on_odom(m):
            with lock:
                odom[m.header.stamp] = m

        def on_truth(m):
            with lock:
                truth[m.header.stamp] = m

        rospy.Subscriber("/zerg1/odom", Odometry, on_odom, queue_size=1000)
        rospy.Subscriber("/sim/zerg1/pose", PoseStamped, on_truth, queue_size=1000)
        deadline = time.time() + 75.0  # wall time: the bag runs in sim time
        while time.time() < deadline:
            with lock:
                if len(odom) >= expected and len(truth) >= expected:
                    break
            time.sleep(0.1)
        with lock:
            self.assertEqual(len(truth), expected, "ground truth messages replayed")
            self.assertEqual(len(odom), expected, "one odometry message per replayed increment")
            stamps = sorted(truth)
            worst = 0.0
            for s in stamps:
                o, g = odom[s].pose.pose, truth[s].pose
                worst = max(worst, math.hypot(o.position.x - g.position.x, o.position.y - g.position.y))
                yaw_o = 2.0 * math.atan2(o.orientation.z, o.orientation.w)
                yaw_g = 2.0 * math.atan2(g.orientation.z, g.orientation.w)
                self.assertLess(abs(math.atan2(math.sin(yaw_o - yaw_g), math.cos(yaw_o - yaw_g))), 1e-6)
            self.assertLess(worst, 1e-6, "worst position error %.3g m" % worst)
            # Uncertainty grows along the drive: the position variance after two laps exceeds that after one.
            mid, end = odom[stamps[len(stamps) // 2 - 1]], odom[stamps[-1]]

            def var(m):
                return m.pose.covariance[0] + m.pose.covariance[7]
            self.assertGreater(var(end), var(mid))
            self.assertGreater(var(mid), 0.0)
        # The test ran in the bag's time, not wall time.
        self.assertGreaterEqual(rospy.get_time(), 1000.0)


if __name__ == "__main__":
    rospy.init_node("dead_reckoning_replay_test")
    rostest.rosrun("rescue_test", "dead_reckoning_replay", DeadReckoningReplayTest)
