#!/usr/bin/env python3
"""rostest node of hokuyo_emulated.test: feeds the emulator numbered scans, checks that the driver publishes them
exactly (1 mm quantisation, the URG-04LX's angles, no return as +inf), and that under each fault nothing corrupt is
published, the faults are counted, and streaming resumes (reconnecting after silence and unplugging)."""
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String

BEAMS = 683


def pattern(k):
    """Scan k: beam i at 0.5 + ((k * 7 + i) % 3000) mm steps, every 50th beam no return."""
    return [float("inf") if i % 50 == 0 else 0.5 + ((k * 7 + i) % 3000) * 0.001 for i in range(BEAMS)]


class HokuyoEmulated(unittest.TestCase):
    def test_stream_and_faults(self):
        lock = threading.Lock()
        got, diag = [], {}

        def on_scan(m):
            with lock:
                got.append(m)

        def on_diag(m):
            with lock:
                for s in m.status:
                    if "hokuyo" in s.name and "device" in s.name:
                        diag.update({kv.key: kv.value for kv in s.values})
                        diag["_level"] = s.level

        rospy.Subscriber("/driver/scan", LaserScan, on_scan, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=20)
        feed = rospy.Publisher("/emu/scan_in", LaserScan, queue_size=10)
        fault = rospy.Publisher("/emulator/fault", String, queue_size=10, latch=False)
        sent = {}
        k = [0]

        def send_for(seconds):
            end = time.time() + seconds
            while time.time() < end and not rospy.is_shutdown():
                m = LaserScan()
                m.header.stamp = rospy.Time.now()
                m.ranges = pattern(k[0])
                sent[k[0]] = m.header.stamp.to_sec()
                feed.publish(m)
                k[0] += 1
                time.sleep(0.1)

        def count():
            with lock:
                return len(got)

        # Normal operation (the driver connects within its back-off).
        send_for(4.0)
        n0 = count()
        self.assertGreater(n0, 15, "the driver published %d scans in 4 s" % n0)
        with lock:
            m = got[-1]
        self.assertEqual(len(m.ranges), BEAMS)
        self.assertAlmostEqual(m.angle_min, (44 - 384) * 2 * math.pi / 1024, places=5)
        self.assertAlmostEqual(m.angle_increment, 2 * math.pi / 1024, places=6)
        self.assertAlmostEqual(m.range_max, 5.6, places=3)
        self.assertEqual(m.header.frame_id, "laser")
        # Faults one after the other, streaming in between.
        for f, seconds in (("corrupt 5", 2.0), ("garbage 5", 2.0), ("truncate 3", 2.0), ("silence 2.5", 5.0),
                           ("unplug 2", 6.0)):
            before = count()
            fault.publish(String(data=f))
            send_for(seconds)
            self.assertGreater(count(), before + 5, "no streaming after '%s'" % f)
        time.sleep(1.5)
        with lock:
            scans, d = list(got), dict(diag)
        # Every published scan is one that was sent, exactly: identify it by its stamp and compare all beams.
        stamps = sorted(sent.items(), key=lambda kv: kv[1])
        for m in scans:
            t = m.header.stamp.to_sec()
            kk, ts = min(stamps, key=lambda kv: abs(kv[1] - t))
            self.assertLess(abs(ts - t), 0.05, "a scan stamped %.3f matches nothing sent (nearest %.3f)" % (t, ts))
            want = pattern(kk)
            for i, (a, b) in enumerate(zip(m.ranges, want)):
                if math.isinf(b):
                    self.assertTrue(math.isinf(a), "beam %d of scan %d: %f for no return" % (i, kk, a))
                else:
                    self.assertAlmostEqual(a, b, delta=0.0011, msg="beam %d of scan %d" % (i, kk))
        self.assertGreaterEqual(int(d.get("replies dropped: bad checksum", 0)) + int(d.get("replies dropped: malformed", 0)), 3, d)
        self.assertGreaterEqual(int(d.get("connections lost", 0)), 2, d)
        self.assertGreaterEqual(int(d.get("connections", 0)), 3, d)
        self.assertEqual(d.get("serial"), "EMU0000001")


if __name__ == "__main__":
    rospy.init_node("hokuyo_emulated_test")
    rostest.rosrun("rescue_drivers", "hokuyo_emulated", HokuyoEmulated)
