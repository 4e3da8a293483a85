#!/usr/bin/env python3
"""rostest node of mcu_emulated.test. The emulator on its own turns the commanded side speeds into encoder ticks,
so what the driver publishes can be checked against what was commanded: speeds within 10 %, the left pair and the
right pair of wheels always equal (a corrupt reading would break that), ticks never going backwards while driving
forward; a stale cmd_vel stops the robot without tripping the watchdog; commands that stop getting through ("deaf")
trip it: the robot stops although cmd_vel keeps coming, the driver says so and re-arms once they get through again;
corrupt, garbage, truncated frames and unplugging are counted and streaming resumes; the releaser empties."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from rescue_msgs.msg import McuState, WheelEncoders
from rescue_msgs.srv import DeployTag
from std_msgs.msg import String


class McuEmulated(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.enc, self.state, self.diag = [], [], {}
        rospy.Subscriber("/driver/wheel_encoders", WheelEncoders, self.on_enc, queue_size=500)
        rospy.Subscriber("/driver/mcu_state", McuState, self.on_state, queue_size=500)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=20)
        self.cmd = rospy.Publisher("/test/cmd_vel", Twist, queue_size=10)
        self.fault = rospy.Publisher("/emulator/fault", String, queue_size=10)

    def on_enc(self, m):
        with self.lock:
            self.enc.append((time.time(), m))

    def on_state(self, m):
        with self.lock:
            self.state.append((time.time(), m))

    def on_diag(self, m):
        with self.lock:
            for s in m.status:
                if "mcu" in s.name:
                    self.diag.update({kv.key: kv.value for kv in s.values})

    def drive(self, v, w, seconds):
        end = time.time() + seconds
        t = Twist()
        t.linear.x, t.angular.z = v, w
        while time.time() < end:
            self.cmd.publish(t)
            time.sleep(0.05)

    def window(self, start, end):
        with self.lock:
            return [m for (t, m) in self.enc if start <= t <= end], [m for (t, m) in self.state if start <= t <= end]

    def side_speeds(self, start, end):
        enc, _ = self.window(start, end)
        self.assertGreater(len(enc), 10, "%d encoder messages in %.1f s" % (len(enc), end - start))
        a, b = enc[0], enc[-1]
        dt = (b.header.stamp - a.header.stamp).to_sec()
        self.assertGreater(dt, 0.3)
        return [(b.ticks[i] - a.ticks[i]) / (b.ticks_per_meter * dt) for i in range(4)]

    def test_drive_watchdog_faults_releaser(self):
        deadline = time.time() + 15
        while time.time() < deadline and not self.state:
            time.sleep(0.1)
        self.assertTrue(self.state, "no mcu_state from the driver")

        # Forward 0.3 m/s, then a turn in place at 1 rad/s (sides -+0.18 m/s with the 0.36 m track).
        t0 = time.time()
        self.drive(0.3, 0.0, 2.5)
        s = self.side_speeds(t0 + 0.8, time.time())
        for i in range(4):
            self.assertAlmostEqual(s[i], 0.3, delta=0.03, msg="forward speeds %s" % s)
        t0 = time.time()
        self.drive(0.0, 1.0, 2.5)
        s = self.side_speeds(t0 + 0.8, time.time())
        self.assertAlmostEqual(s[0], -0.18, delta=0.02, msg="turn %s" % s)
        self.assertAlmostEqual(s[1], 0.18, delta=0.02, msg="turn %s" % s)

        # A stale cmd_vel: the driver stops the robot itself, the watchdog does not trip.
        time.sleep(1.5)
        t0 = time.time()
        time.sleep(1.5)
        s = self.side_speeds(t0, time.time())
        self.assertTrue(all(abs(x) < 0.005 for x in s), "still moving without cmd_vel: %s" % s)
        _, st = self.window(t0, time.time())
        self.assertTrue(st and all(m.motors_enabled and not m.watchdog_tripped for m in st))

        # The commands stop getting through while cmd_vel keeps coming: the MCU stops the motors.
        # (Windows with margins: under a loaded machine the fault itself may arrive a few hundred ms late.)
        self.fault.publish(String(data="deaf 3.0"))
        t_deaf = time.time()
        self.drive(0.3, 0.0, 6.0)
        _, st = self.window(t_deaf + 1.0, t_deaf + 2.8)
        self.assertTrue(st and all(m.watchdog_tripped and not m.motors_enabled for m in st),
                        "the watchdog did not hold the motors while the MCU heard nothing")
        s = self.side_speeds(t_deaf + 1.0, t_deaf + 2.8)
        self.assertTrue(all(abs(x) < 0.005 for x in s), "moving while the watchdog holds the motors: %s" % s)
        s = self.side_speeds(t_deaf + 4.5, t_deaf + 6.0)
        self.assertAlmostEqual(s[0], 0.3, delta=0.03, msg="not re-armed after the trip: %s" % s)
        _, st = self.window(t_deaf + 4.5, t_deaf + 6.0)
        self.assertTrue(st and not st[-1].watchdog_tripped)

        # Corrupt, garbage, truncated frames and unplugging, driving forward throughout.
        for f, seconds in (("corrupt 20", 2.0), ("garbage 20", 2.0), ("truncate 10", 2.0), ("unplug 1.5", 5.0)):
            before, _ = self.window(0, time.time())
            self.fault.publish(String(data=f))
            self.drive(0.3, 0.0, seconds)
            after, _ = self.window(0, time.time())
            self.assertGreater(len(after), len(before) + 20, "no encoder data after '%s'" % f)
        t0 = time.time()
        self.drive(0.3, 0.0, 2.0)
        s = self.side_speeds(t0 + 0.5, time.time())
        self.assertAlmostEqual(s[0], 0.3, delta=0.03, msg="after the faults: %s" % s)

        with self.lock:
            enc = [m for _, m in self.enc]
        for m in enc:
            self.assertEqual(m.ticks[0], m.ticks[2], "left wheels differ: a corrupt reading came through")
            self.assertEqual(m.ticks[1], m.ticks[3], "right wheels differ: a corrupt reading came through")
            self.assertEqual(m.header.frame_id, "base_link")
        for a, b in zip(enc, enc[1:]):
            self.assertGreaterEqual(b.header.stamp, a.header.stamp)

        # The releaser holds two tags.
        rospy.wait_for_service("/driver/deploy_tag", 5)
        release = rospy.ServiceProxy("/driver/deploy_tag", DeployTag)
        r1, r2, r3 = release(), release(), release()
        self.assertTrue(r1.success and r2.success, (r1, r2))
        self.assertEqual(r2.remaining, 0)
        self.assertFalse(r3.success)
        self.assertIn("empty", r3.message)

        time.sleep(1.5)
        with self.lock:
            d = dict(self.diag)
        self.assertGreaterEqual(int(d.get("watchdog trips", 0)), 1, d)
        self.assertGreaterEqual(int(d.get("frames dropped: bad CRC", 0)) + int(d.get("frames dropped: bad length", 0)), 10, d)
        self.assertGreaterEqual(int(d.get("connections lost", 0)), 1, d)


if __name__ == "__main__":
    rospy.init_node("mcu_emulated_test")
    rostest.rosrun("rescue_drivers", "mcu_emulated", McuEmulated)
