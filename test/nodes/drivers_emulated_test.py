#!/usr/bin/env python3
"""rostest node of drivers_emulated.test: the Zerg's sensor topics must come from its drivers (not the simulator),
carry exactly what the simulator fed the emulators (every scan's 683 ranges to the millimetre, every encoder reading
to the tick: no corrupt reading passes the protocols), stamped within a few milliseconds of the simulator's time
stamps (the drivers' clock synchronisation), with every tag the simulator's reader saw also read by the real RFID
driver; a cmd_vel reaches the simulator through the MCU protocol; and the stack above the drivers works: the scan
matcher's odometry ends near the true pose, and DRFID-SLAM learns the responder's edge through a tag's memory that
was read and written over the reader's serial protocol."""
import bisect
import math
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rescue_msgs.msg import McuState, RfidDetection, RfidGraph, WheelEncoders
from sensor_msgs.msg import Imu, LaserScan

from drfid_keys import key  # beside this script

SIM_EPOCH = 1767225600.0  # rescue_sim's clock at the start of a scenario
START = (0.5, 0.6)        # zerg1's start in arena.yaml (heading 0)
TOPICS = {"/zerg1/scan": LaserScan, "/zerg1/imu/data": Imu, "/zerg1/wheel_encoders": WheelEncoders,
          "/zerg1/mcu_state": McuState, "/zerg1/rfid/detections": RfidDetection,
          "/lurker1/scan": LaserScan, "/lurker1/scan_tilt": LaserScan, "/lurker1/imu/data": Imu, "/lurker1/mcu_state": McuState}


class DriversEmulated(unittest.TestCase):
    def test_stack_on_emulated_drivers(self):
        lock = threading.Lock()
        got = {t: [] for t in TOPICS}
        fed = {"scan": [], "enc": [], "rfid": [], "imu": []}
        odom, truth, graphs, forwarded = [], [], {}, []

        def keep(store, m):
            with lock:
                store.append(m)

        for t, cls in TOPICS.items():
            rospy.Subscriber(t, cls, lambda m, t=t: keep(got[t], m), queue_size=500)
        rospy.Subscriber("/zerg1/device/scan", LaserScan, lambda m: keep(fed["scan"], m), queue_size=500)
        rospy.Subscriber("/zerg1/device/wheel_encoders", WheelEncoders, lambda m: keep(fed["enc"], m), queue_size=500)
        rospy.Subscriber("/zerg1/device/rfid/detections", RfidDetection, lambda m: keep(fed["rfid"], m), queue_size=500)
        rospy.Subscriber("/zerg1/device/imu/data", Imu, lambda m: keep(fed["imu"], m), queue_size=2000)
        rospy.Subscriber("/zerg1/device/cmd_vel", Twist, lambda m: keep(forwarded, m), queue_size=50)
        rospy.Subscriber("/zerg1/odom", Odometry, lambda m: keep(odom, m), queue_size=500)
        rospy.Subscriber("/sim/zerg1/ground_truth", Odometry, lambda m: keep(truth, m), queue_size=2000)
        for a in ("zerg1", "responder1"):
            rospy.Subscriber("/%s/drfid/graph" % a, RfidGraph, lambda m, a=a: graphs.__setitem__(a, m), queue_size=5)
        cmd = rospy.Publisher("/zerg1/cmd_vel", Twist, queue_size=10)

        # Wall-clock sleeps throughout: the simulated clock stops when the scenario ends.
        sent = False
        deadline = time.time() + 85.0
        while time.time() < deadline:
            time.sleep(0.1)
            t = rospy.Time.now().to_sec() - SIM_EPOCH
            if t > 16.0 and not sent:  # a second of teleoperation near the end, through the MCU protocol
                tw = Twist()
                tw.linear.x, tw.angular.z = 0.2, 0.5
                for _ in range(10):
                    cmd.publish(tw)
                    time.sleep(0.1)
                sent = True
            if t > 19.5:
                break
        time.sleep(1.0)

        # The sensor topics are published by the drivers in the robot's manager, not by the simulator.
        pubs = {t: nodes for t, nodes in rosgraph.Master("/drivers_emulated_test").getSystemState()[0]}
        for t in TOPICS:
            manager = "/%s/manager" % t.split("/")[1]
            self.assertEqual(pubs.get(t), [manager], "%s published by %s" % (t, pubs.get(t)))

        with lock:
            g = {t: list(v) for t, v in got.items()}
            f = {k: list(v) for k, v in fed.items()}
            od, tr, fw, gr = list(odom), list(truth), list(forwarded), dict(graphs)
        self.assertGreater(len(g["/zerg1/scan"]), 150, "scans: %d in 20 s at 10 Hz" % len(g["/zerg1/scan"]))
        self.assertGreater(len(g["/zerg1/imu/data"]), 1500)
        self.assertGreater(len(g["/zerg1/wheel_encoders"]), 300)

        # Every scan is one the simulator fed, at the URG's angles (within half a beam), to the millimetre, stamped within 1.5 ms of it: the emulated sensor's
        # millisecond clock is the simulator's, and the driver takes its stamps from it (device_clock_is_ros_time),
        # not from its own view of /clock, which lags under load.
        # A driver's message stamped before the first fed one this test received came from a fed message published
        # before this test's subscription connected: it has nothing to be compared with and is left out (at most 1 s).
        def after_first_fed(driven, fed_msgs):
            t0 = min(m.header.stamp.to_sec() for m in fed_msgs) - 0.0015
            kept = [m for m in driven if m.header.stamp.to_sec() >= t0]
            self.assertLess(driven[-1].header.stamp.to_sec() - driven[0].header.stamp.to_sec()
                            - (kept[-1].header.stamp.to_sec() - kept[0].header.stamp.to_sec()), 1.0,
                            "more than 1 s of driver messages before the first fed one")
            return kept

        fed_scans = {round(m.header.stamp.to_sec(), 3): m for m in f["scan"]}
        worst_stamp = 0.0
        for m in after_first_fed(g["/zerg1/scan"], f["scan"]):
            self.assertEqual(m.header.frame_id, "zerg1/laser")
            self.assertEqual(len(m.ranges), 683)
            src = min(fed_scans.values(), key=lambda s: abs((s.header.stamp - m.header.stamp).to_sec()))
            dt = abs((src.header.stamp - m.header.stamp).to_sec())
            worst_stamp = max(worst_stamp, dt)
            # The URG measures at its own step angles; the emulator gives each step the fed beam nearest its angle.
            for k, a in enumerate(m.ranges):
                j = int(round((m.angle_min + k * m.angle_increment - src.angle_min) / src.angle_increment))
                b = src.ranges[j] if 0 <= j < len(src.ranges) else float("inf")
                if src.range_min <= b <= src.range_max and math.isfinite(b):
                    self.assertAlmostEqual(a, b, delta=0.0011, msg="beam %d differs from the fed scan %.4f s from it" % (k, dt))
                elif math.isnan(b):  # a failed beam (REP 117) stays one through the URG's error code
                    self.assertTrue(math.isnan(a), "beam %d: the fed scan's failed beam came out as %r" % (k, a))
                else:
                    self.assertTrue(math.isinf(a), "beam %d: a return where the fed scan has none" % k)
        self.assertLess(worst_stamp, 0.0015, "a scan's stamp is %.3f s off the simulator's" % worst_stamp)

        # Every encoder reading is one the simulator fed, to the tick, stamped within 1 ms of it (the MCU counts us).
        fed_enc = {}  # ticks -> stamps (a robot at rest repeats its ticks)
        for m in f["enc"]:
            fed_enc.setdefault(tuple(m.ticks), []).append(m.header.stamp.to_sec())
        worst = 0.0
        for m in after_first_fed(g["/zerg1/wheel_encoders"], f["enc"]):
            self.assertIn(tuple(m.ticks), fed_enc, "an encoder reading that was never fed: %s" % (m.ticks,))
            worst = max(worst, min(abs(t - m.header.stamp.to_sec()) for t in fed_enc[tuple(m.ticks)]))
            self.assertEqual(m.ticks_per_meter, 20000.0)
        self.assertLess(worst, 0.001, "an encoder stamp is %.4f s off the simulator's" % worst)
        # Every IMU sample is one the simulator fed (orientation to float precision), with its stamp to the Xsens'
        # 0.1 ms sample time.
        fed_imu = sorted((m.header.stamp.to_sec(), m) for m in f["imu"])
        fed_t = [t for t, _ in fed_imu]
        worst_imu = 0.0
        for m in after_first_fed(g["/zerg1/imu/data"], f["imu"]):
            self.assertEqual(m.header.frame_id, "zerg1/imu")
            t = m.header.stamp.to_sec()
            i = bisect.bisect_left(fed_t, t)
            src = min((fed_imu[j] for j in (i - 1, i) if 0 <= j < len(fed_imu)), key=lambda p: abs(p[0] - t))
            worst_imu = max(worst_imu, abs(src[0] - t))
            self.assertAlmostEqual(m.orientation.z, src[1].orientation.z, delta=1e-5, msg="an IMU sample that was never fed")
        self.assertLess(worst_imu, 0.0002, "an IMU stamp is %.4f s off the simulator's" % worst_imu)
        # The Lurker: both lasers in their own frames, flipper angles from its MCU, no wheel encoders.
        self.assertGreater(len(g["/lurker1/scan_tilt"]), 150)
        self.assertTrue(all(m.header.frame_id == "lurker1/laser_tilt" for m in g["/lurker1/scan_tilt"]))
        self.assertTrue(all(m.header.frame_id == "lurker1/laser" for m in g["/lurker1/scan"]))
        lst = g["/lurker1/mcu_state"]
        self.assertGreater(len(lst), 100)
        self.assertTrue(all(math.isfinite(m.front_flipper_angle) and math.isfinite(m.rear_flipper_angle) for m in lst))
        self.assertNotIn("/lurker1/wheel_encoders", pubs)
        st = g["/zerg1/mcu_state"][-1]
        self.assertTrue(st.motors_enabled and not st.watchdog_tripped)
        self.assertEqual(st.frames_dropped, 0)

        # Every tag the simulated reader saw, the real driver read too, within 0.3 s.
        first_fed, first_read = {}, {}
        for m in f["rfid"]:
            first_fed.setdefault(m.uid, m.header.stamp.to_sec())
        for m in g["/zerg1/rfid/detections"]:
            first_read.setdefault(m.uid, m.header.stamp.to_sec())
            self.assertEqual(m.agent, "zerg1")
        self.assertTrue(first_fed, "the simulator's reader saw no tag")
        for uid, t in first_fed.items():
            self.assertIn(uid, first_read, "tag %s never read by the driver" % uid)
            self.assertLess(abs(first_read[uid] - t), 0.3, "tag %s first read %.2f s after the simulator's" % (uid, first_read[uid] - t))

        # The teleoperation reached the simulator through the MCU (side speeds in mm/s and back).
        self.assertTrue(fw, "no cmd_vel forwarded by the MCU emulator")
        self.assertTrue(any(abs(m.linear.x - 0.2) < 0.002 and abs(m.angular.z - 0.5) < 0.01 for m in fw), fw[:3])

        # The scan matcher on the drivers' data ends near the truth (odom is the start frame; heading 0 at the start).
        self.assertTrue(od and tr)
        end = od[-1]
        tt = min(tr, key=lambda m: abs((m.header.stamp - end.header.stamp).to_sec()))
        ex = end.pose.pose.position.x - (tt.pose.pose.position.x - START[0])
        ey = end.pose.pose.position.y - (tt.pose.pose.position.y - START[1])
        self.assertLess(math.hypot(ex, ey), 0.3, "odometry ends %.2f m from the truth" % math.hypot(ex, ey))
        print("drivers_emulated: %d scans (worst stamp %.1f ms), %d encoder readings (worst stamp %.1f ms), %d IMU samples "
              "(worst %.2f ms), %d tags read, odometry ends %.3f m from the truth" % (
                  len(g["/zerg1/scan"]), 1e3 * worst_stamp, len(g["/zerg1/wheel_encoders"]), 1e3 * worst,
                  len(g["/zerg1/imu/data"]), 1e3 * worst_imu, len(first_read), math.hypot(ex, ey)))

        # DRFID through the tags, read and written over the reader's protocol.
        self.assertIn("zerg1", gr, "the Zerg's DRFID agent published no graph")
        knows = {e.from_uid for e in gr["zerg1"].edges}
        self.assertTrue(any(key(u) == key("start/responder1") for u in knows),
                        "the Zerg never learned the responder's edge through a tag: %s" % sorted(knows))


if __name__ == "__main__":
    rospy.init_node("drivers_emulated_test")
    rostest.rosrun("rescue_test", "drivers_emulated", DriversEmulated)
