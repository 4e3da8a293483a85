#!/usr/bin/env python3
"""rostest node: every sensor topic of the simulator arrives at its configured rate (sim time), services answer."""
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid, Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image, Imu, LaserScan

from rescue_msgs.msg import McuState, RadioLinks, WheelEncoders
from rescue_msgs.srv import DeployTag, ReadTag

# topic -> (type, Hz) from test/data/arena.yaml and the scenario defaults.
EXPECTED = {
    "/zerg1/scan": (LaserScan, 10.0),
    "/lurker1/scan": (LaserScan, 10.0),
    "/lurker1/scan_tilt": (LaserScan, 10.0),
    "/zerg1/imu/data": (Imu, 100.0),
    "/responder1/imu/data": (Imu, 100.0),
    "/zerg1/wheel_encoders": (WheelEncoders, 20.0),
    "/zerg1/mcu_state": (McuState, 20.0),
    "/lurker1/mcu_state": (McuState, 20.0),
    "/zerg1/camera_color/image_raw": (Image, 2.0),
    "/lurker1/camera_thermal/image_raw": (Image, 2.0),
    "/sim/zerg1/ground_truth": (Odometry, 50.0),
    "/sim/responder1/ground_truth": (Odometry, 50.0),
    "/sim/radio": (RadioLinks, 1.0),
}
WINDOW = (3.0, 9.0)  # s after the scenario start, in sim time


class TopicRates(unittest.TestCase):
    def test_rates_and_services(self):
        stamps = {t: [] for t in EXPECTED}
        lock = threading.Lock()
        for topic, (cls, _) in EXPECTED.items():
            def cb(m, topic=topic):
                with lock:
                    stamps[topic].append(m.header.stamp.to_sec())
            rospy.Subscriber(topic, cls, cb, queue_size=500)
        clock = []
        rospy.Subscriber("/clock", Clock, lambda m: clock.append(m.clock.to_sec()), queue_size=1000)
        grid = rospy.wait_for_message("/sim/map", OccupancyGrid, timeout=30)
        self.assertEqual((grid.info.width, grid.info.height), (80, 60))
        start = 1767225600.0
        deadline = time.time() + 60
        while time.time() < deadline and (not clock or clock[-1] < start + WINDOW[1] + 1.0):
            time.sleep(0.1)
        self.assertTrue(clock and clock[-1] >= start + WINDOW[1], "sim time did not advance far enough")
        with lock:
            for topic, (_, hz) in EXPECTED.items():
                n = sum(1 for s in stamps[topic] if start + WINDOW[0] <= s < start + WINDOW[1])
                expected = hz * (WINDOW[1] - WINDOW[0])
                self.assertGreaterEqual(n, 0.95 * expected, "%s: %d messages, expected %.0f" % (topic, n, expected))
                self.assertLessEqual(n, expected + 1, "%s: %d messages, expected %.0f" % (topic, n, expected))
        # /clock at 100 Hz: the step between consecutive clock messages. Counting them would measure this Python
        # node (on a loaded machine it misses some, and rospy's own sim-time subscription shares the connection);
        # the most common step does not depend on what is missed.
        ticks = sorted(set(round(s, 4) for s in clock if start + WINDOW[0] <= s < start + WINDOW[1]))
        steps = np.round(np.diff(ticks), 4)
        self.assertGreater(len(ticks), 0.3 * 100 * (WINDOW[1] - WINDOW[0]), "%d clock messages" % len(ticks))
        values, counts = np.unique(steps, return_counts=True)
        self.assertAlmostEqual(float(values[np.argmax(counts)]), 0.01, places=4)
        self.assertGreaterEqual(float(steps.min()), 0.0099, "a clock step below 10 ms")

        # Services: the Lurker drops its one tag on request and reads the memory of the tag under it.
        rospy.wait_for_service("/lurker1/deploy_tag", timeout=10)
        deploy = rospy.ServiceProxy("/lurker1/deploy_tag", DeployTag)
        r = deploy()
        self.assertTrue(r.success, r.message)
        self.assertEqual(len(r.uid), 16)
        self.assertEqual(r.remaining, 0)
        self.assertFalse(deploy().success)  # the releaser is empty now
        read = rospy.ServiceProxy("/lurker1/rfid/read", ReadTag)
        got = read(uid=r.uid, offset=0, length=8)
        self.assertTrue(got.success, got.message)
        self.assertEqual(list(bytearray(got.memory.data)), [0] * 8)
        self.assertEqual(got.memory.capacity_bytes, 256)
        far = read(uid="E0070000000000A1", offset=0, length=4)
        self.assertFalse(far.success)


if __name__ == "__main__":
    rospy.init_node("topic_rates_test")
    rostest.rosrun("rescue_sim", "topic_rates", TopicRates)
