#!/usr/bin/env python3
"""rostest node: drives the ScanMatcher nodelet with ray-cast scans of a 6 x 4 m room and wheel displacements that
over-report the distance by 20 %, plus bad input; the matched pose must follow the truth, not the wheels. Then, with
scans that return nothing (odometry only) and wheels that turn 0.6 deg per step that the robot does not, the IMU
heading on imu/data must hold the matcher's heading."""
import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, LaserScan

from rescue_msgs.msg import Displacement2D

# Walls of the room (m), the robot starts at (2, 2) facing +x; the laser sits 0.1 m ahead of base_link.
WALLS = [((0, 0), (6, 0)), ((6, 0), (6, 4)), ((6, 4), (0, 4)), ((0, 4), (0, 0)), ((3, 0), (3, 1)), ((4.5, 3), (4.5, 4))]


def cast(px, py, th, n=361, fov=math.radians(240), rmax=8.0):
    ranges = []
    for i in range(n):
        a = th - fov / 2 + i * fov / (n - 1)
        dx, dy = math.cos(a), math.sin(a)
        best = rmax
        for (x0, y0), (x1, y1) in WALLS:
            ex, ey = x1 - x0, y1 - y0
            den = dx * ey - dy * ex
            if abs(den) < 1e-12:
                continue
            t = ((x0 - px) * ey - (y0 - py) * ex) / den
            u = ((x0 - px) * dy - (y0 - py) * dx) / den
            if t > 0 and 0 <= u <= 1:
                best = min(best, t)
        ranges.append(best)
    return ranges, fov, n


class ScanMatcherNodeletTest(unittest.TestCase):
    def setUp(self):
        self.odom, self.diag = [], {}
        self.lock = threading.Lock()
        rospy.Subscriber("/zerg1/odom", Odometry, self._on_odom, queue_size=200)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self._on_diag, queue_size=10)
        self.scan_pub = rospy.Publisher("/zerg1/scan", LaserScan, queue_size=50)
        self.disp_pub = rospy.Publisher("/zerg1/displacement", Displacement2D, queue_size=200)
        self.imu_pub = rospy.Publisher("/zerg1/imu/data", Imu, queue_size=200)
        deadline = rospy.Time.now() + rospy.Duration(20)
        while (self.scan_pub.get_num_connections() == 0 or self.disp_pub.get_num_connections() == 0
               or self.imu_pub.get_num_connections() == 0) and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        self.assertGreater(self.scan_pub.get_num_connections(), 0, "the nodelet never subscribed to scan")

    def _on_odom(self, m):
        with self.lock:
            self.odom.append(m)

    def _on_diag(self, m):
        with self.lock:
            for s in m.status:
                if "scan matcher" in s.name:
                    self.diag = {kv.key: kv.value for kv in s.values}

    def _scan(self, stamp, x, y, th, corrupt=None):
        r, fov, n = cast(x + 0.1 * math.cos(th), y + 0.1 * math.sin(th), th)
        m = LaserScan()
        m.header.stamp = stamp
        m.header.frame_id = "zerg1/laser"
        m.angle_min, m.angle_max = -fov / 2, fov / 2
        m.angle_increment = fov / (n - 1)
        m.range_min, m.range_max = 0.02, 8.0
        m.ranges = r
        if corrupt == "nan":
            m.ranges = [float("nan") if i % 3 == 0 else v for i, v in enumerate(r)]
        elif corrupt == "empty":
            m.ranges = []
        self.scan_pub.publish(m)

    def _disp(self, stamp, d, alpha=0.0, alpha_variance=0.0005 ** 2):
        m = Displacement2D()
        m.header.stamp = stamp
        m.agent = "zerg1"
        m.d, m.alpha = d, alpha
        # Rough-terrain wheel noise, 10 cm/sqrt(m) (these wheels over-report by 20 %: 2 cm per 12 cm step, about half
        # a sigma; at 5 cm/sqrt(m) the bias was more than a sigma per step, and a match that counts each metre of wall
        # once, as the matcher does now, could not outweigh it). The matcher weighs it against the scan (eqs 3.8,
        # 3.9); with the default 0.8 cm/m the fusion would rightly trust such wheels more than one scan.
        m.covariance = [0.10 ** 2 * abs(d), 0.0, 0.0, alpha_variance]
        self.disp_pub.publish(m)

    def _imu(self, stamp, yaw):
        m = Imu()
        m.header.stamp = stamp
        m.header.frame_id = "zerg1/imu"
        m.orientation.z, m.orientation.w = math.sin(0.5 * yaw), math.cos(0.5 * yaw)
        m.angular_velocity_covariance[0] = -1.0  # no gyro (REP 145): the yaw as it is, at the compass's sigma
        self.imu_pub.publish(m)

    def _wait(self, predicate, seconds=15.0):
        deadline = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < deadline:
            with self.lock:
                if predicate():
                    return True
            rospy.sleep(0.05)
        return False

    def test_follows_the_room_and_survives_bad_input(self):
        t0 = rospy.Time.now()
        # 15 steps of 0.1 m along +x (truth 1.5 m); the wheels report 0.12 m per step. Each scan is sent before the
        # displacement that reaches its stamp (odometry lags the laser), so it must wait for it.
        for k in range(16):
            stamp = t0 + rospy.Duration(0.1 * k)
            corrupt = "nan" if k == 6 else None
            self._scan(stamp, 2.0 + 0.1 * k, 2.0, 0.0, corrupt)
            if k == 8:
                self._scan(stamp + rospy.Duration(0.001), 2.0, 2.0, 0.0, "empty")  # malformed
                self._scan(t0, 2.0, 2.0, 0.0)  # out of order
            rospy.sleep(0.03)
            self._disp(stamp + rospy.Duration(0.05), 0.12)
            rospy.sleep(0.03)
        self._disp(t0 + rospy.Duration(2.0), 0.0)  # releases the last scan
        self.assertTrue(self._wait(lambda: len(self.odom) >= 15), "got %d odometry messages" % len(self.odom))
        rospy.sleep(0.3)
        with self.lock:
            last = self.odom[-1]
        x = last.pose.pose.position.x
        print("scan_matcher_nodelet: matched x %.3f m (truth 1.5, wheels 1.8)" % x)
        # Truth: 1.5 m; wheels alone: 1.8 m. The matcher must be much nearer the truth.
        self.assertLess(abs(x - 1.5), 0.08, "matched x %.3f m (truth 1.5, wheels 1.8)" % x)
        self.assertLess(abs(last.pose.pose.position.y), 0.05)
        self.assertEqual(last.header.frame_id, "zerg1/odom")
        self.assertTrue(self._wait(lambda: self.diag.get("dropped malformed scans") == "1", 10.0), str(self.diag))
        with self.lock:
            self.assertEqual(self.diag.get("dropped out-of-order scans"), "1")
            self.assertNotEqual(self.diag.get("NaN readings skipped"), "0")

    def test_imu_heading_holds_the_heading_of_the_increments(self):
        # Runs after the room test (alphabetical order): the nodelet goes on from its pose there.
        with self.lock:
            start = len(self.odom)
        t0 = rospy.Time.now() + rospy.Duration(1.0)
        steps = 30
        for k in range(steps):
            stamp = t0 + rospy.Duration(0.1 * k)
            self._imu(stamp - rospy.Duration(0.02), 0.3)
            self._imu(stamp + rospy.Duration(0.02), 0.3)
            rospy.sleep(0.02)
            m = LaserScan()  # nothing within range: no match, odometry only
            m.header.stamp = stamp
            m.header.frame_id = "zerg1/laser"
            m.angle_min, m.angle_max = -math.radians(120), math.radians(120)
            m.angle_increment = math.radians(240) / 360
            m.range_min, m.range_max = 0.02, 8.0
            m.ranges = [8.0] * 361
            self.scan_pub.publish(m)
            rospy.sleep(0.02)
            # The wheels turn 0.01 rad a step (claiming 0.01 rad of spread); the IMU says the robot does not turn.
            self._disp(stamp + rospy.Duration(0.05), 0.05, 0.01, 0.01 ** 2)
            rospy.sleep(0.02)
        self._imu(t0 + rospy.Duration(0.1 * steps + 0.5), 0.3)
        self._disp(t0 + rospy.Duration(0.1 * steps + 0.5), 0.0)  # releases the last scan
        self.assertTrue(self._wait(lambda: len(self.odom) >= start + steps),
                        "got %d odometry messages of %d" % (len(self.odom) - start, steps))
        rospy.sleep(0.3)
        with self.lock:
            first, last = self.odom[start], self.odom[-1]

        def yaw(o):
            q = o.pose.pose.orientation
            return 2.0 * math.atan2(q.z, q.w)
        turned = math.atan2(math.sin(yaw(last) - yaw(first)), math.cos(yaw(last) - yaw(first)))
        print("scan_matcher_nodelet: turned %.1f deg with the IMU heading (the wheels alone: %.1f deg)"
              % (math.degrees(turned), math.degrees(0.01 * (steps - 1))))
        # Unaided: 0.29 rad. Aided: held within the lag of a gain of about 0.57 per step (0.008 rad).
        self.assertLess(abs(turned), 0.05)
        self.assertTrue(self._wait(lambda: int(self.diag.get("scans aided by the IMU heading", "0")) >= steps - 2,
                                   10.0), str(self.diag))
        with self.lock:
            self.assertNotEqual(self.diag.get("scans without an IMU heading"), "0")  # the room test had no IMU


if __name__ == "__main__":
    rospy.init_node("scan_matcher_nodelet_test")
    rostest.rosrun("rescue_test", "scan_matcher_nodelet", ScanMatcherNodeletTest)
