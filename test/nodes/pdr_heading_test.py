#!/usr/bin/env python3
"""rostest node: the Pdr nodelet's step headings through a magnetic disturbance (pdr_heading.test).

A synthetic body-worn IMU at 100 Hz (stamps on their own time base, published faster than real time): a walk at
1.25 steps/s, straight east for 20 s, a 90-degree left turn over 4 s, then north for 16 s; the compass (orientation
yaw) reads the true heading + N(0, 2 deg), plus 20 degrees between t = 8 s and 18 s (steel in a collapsed wall);
the gyro reads the true rate + N(0, 0.005 rad/s). Asserted: with the heading filter every step's heading lies within
4 degrees of the truth and the diagnostics count one magnetic disturbance; without it (the same stream) the steps in
the disturbance are about 20 degrees off, so the test can tell the two apart.
"""
import math
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import Imu

from rescue_msgs.msg import Displacement2D

RATE = 100.0
T0 = 1000.0  # s, first stamp
DISTURBED = (8.0, 18.0)  # s after T0
BIAS = math.radians(20.0)


def truth_heading(t):
    if t < 20.0:
        return 0.0
    if t < 24.0:
        return (math.pi / 2) * (t - 20.0) / 4.0
    return math.pi / 2


def truth_rate(t):
    return (math.pi / 2) / 4.0 if 20.0 <= t < 24.0 else 0.0


class PdrHeading(unittest.TestCase):
    def test_heading_through_a_magnetic_disturbance(self):
        steps = {"filtered": [], "raw": []}
        lock = threading.Lock()

        def on_step(key):
            def cb(m):
                with lock:
                    steps[key].append((m.header.stamp.to_sec() - T0, m.alpha))
            return cb
        rospy.Subscriber("/responder1/displacement", Displacement2D, on_step("filtered"), queue_size=200)
        rospy.Subscriber("/raw1/displacement", Displacement2D, on_step("raw"), queue_size=200)
        diag = {}

        def on_diag(m):
            for st in m.status:
                if "responder1" in st.hardware_id or "responder1" in st.name:
                    diag.update({kv.key: kv.value for kv in st.values})
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag)
        pub = rospy.Publisher("/responder1/imu/data", Imu, queue_size=1000)
        deadline = time.monotonic() + 20.0
        # Both nodelets share the manager's one connection.
        while pub.get_num_connections() < 1 and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertGreaterEqual(pub.get_num_connections(), 1, "the Pdr nodelets did not subscribe")
        time.sleep(2.0)  # the second nodelet's subscription too
        rng = np.random.default_rng(11)
        n = int(40.0 * RATE)
        for k in range(n):
            t = k / RATE
            phase = 1.25 * t
            frac = phase - math.floor(phase)
            impact = math.exp(-0.5 * (frac / 0.06) ** 2) + math.exp(-0.5 * ((frac - 1.0) / 0.06) ** 2)
            m = Imu()
            m.header.stamp = rospy.Time.from_sec(T0 + t)
            m.header.frame_id = "responder1/imu"
            yaw = truth_heading(t) + rng.normal(0.0, math.radians(2.0))
            if DISTURBED[0] <= t < DISTURBED[1]:
                yaw += BIAS
            m.orientation.z, m.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            m.angular_velocity.z = truth_rate(t) + rng.normal(0.0, 0.005)
            m.linear_acceleration.x = 0.8 * math.sin(2 * math.pi * frac) + rng.normal(0.0, 0.05)
            m.linear_acceleration.z = 9.81 + (4.0 * impact if t > 0.5 else 0.0) + rng.normal(0.0, 0.05)
            pub.publish(m)
            if k % 50 == 49:
                time.sleep(0.05)  # about 10x real time: the nodelets' queues keep up
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline and (len(steps["filtered"]) < 40 or "magnetic disturbances" not in diag):
            time.sleep(0.2)
        time.sleep(1.5)  # the diagnostics of the whole stream

        def errors(key):
            return [(t, abs(math.degrees(math.atan2(math.sin(a - truth_heading(t)), math.cos(a - truth_heading(t))))))
                    for t, a in steps[key]]
        with lock:
            filtered, raw = errors("filtered"), errors("raw")
        self.assertGreater(len(filtered), 40, "steps detected: %d" % len(filtered))
        worst = max(e for _, e in filtered)
        in_zone_raw = [e for t, e in raw if DISTURBED[0] + 0.5 <= t < DISTURBED[1]]
        rospy.loginfo("pdr heading: %d steps, worst error %.1f deg with the filter; raw compass in the disturbance "
                      "%.1f deg mean; diagnostics %s", len(filtered), worst, np.mean(in_zone_raw), diag)
        self.assertLess(worst, 4.0)
        self.assertGreater(np.mean(in_zone_raw), 15.0)
        self.assertEqual(diag.get("magnetic disturbances"), "1", diag)


if __name__ == "__main__":
    rospy.init_node("pdr_heading_test")
    rostest.rosrun("rescue_test", "pdr_heading", PdrHeading)
