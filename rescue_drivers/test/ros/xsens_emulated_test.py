#!/usr/bin/env python3
"""rostest node of xsens_emulated.test: feeds the emulator numbered IMU samples (the heading encodes the number);
every sample the driver publishes must be one that was fed (orientation, rates and accelerations to float precision),
through corrupt bits, garbage, silence and unplugging; the faults are counted and measuring resumes."""
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import Imu, MagneticField
from std_msgs.msg import String


def sample(k):
    yaw = ((k * 0.013) % 6.0) - 3.0
    return yaw, (0.01 * (k % 7), -0.02, 0.3), (0.1, -0.2 + 0.001 * (k % 11), 9.81)


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class XsensEmulated(unittest.TestCase):
    def test_samples_and_faults(self):
        lock = threading.Lock()
        got, mags, diag = [], [], {}

        def on_imu(m):
            with lock:
                got.append(m)

        def on_mag(m):
            with lock:
                mags.append(m)

        def on_diag(m):
            with lock:
                for s in m.status:
                    if "xsens" in s.name:
                        diag.update({kv.key: kv.value for kv in s.values})

        imu_sub = rospy.Subscriber("/driver/imu", Imu, on_imu, queue_size=500)
        mag_sub = rospy.Subscriber("/driver/mag", MagneticField, on_mag, queue_size=500)
        # Both connected before the first sample: otherwise the first samples' Imu can arrive while their
        # MagneticField is published before its subscription connects (seen once in CI: 607 Imu, 606 MagneticField).
        deadline = time.time() + 10.0
        while time.time() < deadline and (imu_sub.get_num_connections() < 1 or mag_sub.get_num_connections() < 1):
            time.sleep(0.05)
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=20)
        feed = rospy.Publisher("/emu/imu_in", Imu, queue_size=50)
        fault = rospy.Publisher("/emulator/fault", String, queue_size=10)
        k = [0]

        def send_for(seconds):
            end = time.time() + seconds
            while time.time() < end:
                yaw, w, a = sample(k[0])
                m = Imu()
                m.header.stamp = rospy.Time.now()
                m.orientation.z, m.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
                m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = w
                m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = a
                feed.publish(m)
                k[0] += 1
                time.sleep(0.02)

        def count():
            with lock:
                return len(got)

        send_for(4.0)
        self.assertGreater(count(), 50, "the driver published %d samples in 4 s" % count())
        for f, seconds in (("corrupt 10", 2.0), ("garbage 10", 2.0), ("silence 1.5", 4.0), ("unplug 1.5", 5.0)):
            before = count()
            fault.publish(String(data=f))
            send_for(seconds)
            self.assertGreater(count(), before + 20, "no samples after '%s'" % f)
        time.sleep(1.5)
        with lock:
            samples, d, nmag = list(got), dict(diag), len(mags)
        fed = {round(sample(i)[0], 4): i for i in range(k[0])}
        for m in samples:
            self.assertEqual(m.header.frame_id, "imu")
            yaw = yaw_of(m.orientation)
            i = fed.get(round(yaw, 4))
            self.assertIsNotNone(i, "a published heading %.6f was never fed" % yaw)
            _, w, a = sample(i)
            self.assertAlmostEqual(m.angular_velocity.x, w[0], places=5)
            self.assertAlmostEqual(m.linear_acceleration.y, a[1], places=5)
            self.assertAlmostEqual(m.orientation_covariance[8], math.radians(1.0) ** 2, places=9)
        self.assertEqual(nmag, len(samples))
        self.assertGreaterEqual(int(d.get("frames dropped: bad checksum", 0)), 3, d)
        self.assertGreaterEqual(int(d.get("connections lost", 0)), 2, d)


if __name__ == "__main__":
    rospy.init_node("xsens_emulated_test")
    rostest.rosrun("rescue_drivers", "xsens_emulated", XsensEmulated)
