#!/usr/bin/env python3
"""rostest node for elevation_replay.test: the elevation map of a Lurker run over a ramp against the scenario's true
ramp heights (RMS bound), the 3D pose's height at the end, the OctoMap markers and the local grid; bad input injected
on the mapper's own topics (NaN ranges, a frame without transform, a scan 2 s late, a NaN IMU orientation) must be
counted in its diagnostics and must not disturb the map."""
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import Imu, LaserScan
from visualization_msgs.msg import MarkerArray

from rescue_msgs.msg import ElevationMap


def ramp_height(x, y):
    """rescue_sim/test/data/lurker_ramp.yaml: up 0.12 m over x in [1.2, 2.0], down again over [2.0, 2.8]."""
    if not (0.2 <= y <= 1.0):
        return 0.0
    if 1.2 <= x <= 2.0:
        return 0.12 * (x - 1.2) / 0.8
    if 2.0 < x <= 2.8:
        return 0.12 * (2.8 - x) / 0.8
    return 0.0


class ElevationReplay(unittest.TestCase):
    def test_ramp_and_bad_input(self):
        lock = threading.Lock()
        got = {"map": None, "pose": None, "truth": None, "markers": None, "grid": None, "diag": {}}

        def keep(key):
            def cb(m):
                with lock:
                    got[key] = m
            return cb

        def on_diag(m):
            with lock:
                for s in m.status:
                    if "elevation_mapper" in s.name:
                        got["diag"] = {kv.key: kv.value for kv in s.values}

        rospy.Subscriber("/lurker1/elevation_map", ElevationMap, keep("map"), queue_size=2)
        rospy.Subscriber("/lurker1/pose3d", PoseWithCovarianceStamped, keep("pose"), queue_size=10)
        rospy.Subscriber("/sim/lurker1/ground_truth", Odometry, keep("truth"), queue_size=10)
        rospy.Subscriber("/lurker1/octomap_markers", MarkerArray, keep("markers"), queue_size=2)
        rospy.Subscriber("/lurker1/local_grid", OccupancyGrid, keep("grid"), queue_size=2)
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=20)
        scan_pub = rospy.Publisher("/lurker1/scan_tilt", LaserScan, queue_size=5)
        imu_pub = rospy.Publisher("/lurker1/imu/data", Imu, queue_size=5)

        duration = rospy.get_param("~duration", 17.0)
        deadline = time.time() + 100.0
        injected = 0
        start = None
        while time.time() < deadline:
            time.sleep(0.2)
            now = rospy.Time.now()
            if now.to_sec() <= 0:
                continue
            start = start or now.to_sec()
            # Bad input in the middle of the run: a scan of NaN ranges, a scan from a frame tf does not know, and an
            # IMU message with a NaN orientation.
            if 4.0 < now.to_sec() - start < 8.0 and injected < 10:
                bad = LaserScan()
                bad.header.stamp = now
                bad.header.frame_id = "lurker1/laser_tilt"
                bad.angle_min, bad.angle_increment, bad.range_min, bad.range_max = -2.0, 0.01, 0.02, 4.0
                bad.ranges = [float("nan")] * 400
                scan_pub.publish(bad)
                lost = LaserScan()
                lost.header.stamp = now
                lost.header.frame_id = "lurker1/nowhere"
                lost.angle_min, lost.angle_increment, lost.range_min, lost.range_max = -2.0, 0.01, 0.02, 4.0
                lost.ranges = [1.0] * 400
                scan_pub.publish(lost)
                late = LaserScan()  # stamped 2 s before the odometry it would be placed at
                late.header.stamp = now - rospy.Duration(2.0)
                late.header.frame_id = "lurker1/laser_tilt"
                late.angle_min, late.angle_increment, late.range_min, late.range_max = -2.0, 0.01, 0.02, 4.0
                late.ranges = [0.3] * 400  # would put a wall 0.3 m ahead of the robot if it were used
                scan_pub.publish(late)
                imu = Imu()
                imu.header.stamp = now
                imu.orientation.x = float("nan")
                imu_pub.publish(imu)
                injected += 1
            if now.to_sec() - start > duration + 1.0:
                break
        time.sleep(2.0)  # last map, markers and diagnostics
        with lock:
            m, pose, truth, markers, grid, diag = got["map"], got["pose"], got["truth"], got["markers"], got["grid"], dict(got["diag"])
        self.assertIsNotNone(m, "no elevation_map")
        # Heights over the ramp (its cells, 5 cm inside the borders) against the true ramp.
        err2, n = 0.0, 0
        for j in range(m.height):
            for i in range(m.width):
                h = m.heights[j * m.width + i]
                if math.isnan(h):
                    continue
                x = m.origin.position.x + (i + 0.5) * m.resolution
                y = m.origin.position.y + (j + 0.5) * m.resolution
                if not (1.25 < x < 2.75 and 0.25 < y < 0.95):
                    continue
                e = h - ramp_height(x, y)
                err2 += e * e
                n += 1
        self.assertGreater(n, 150, "too few ramp cells mapped: %d" % n)
        rms = math.sqrt(err2 / n)
        rospy.loginfo("elevation_replay: ramp RMS %.4f m over %d cells", rms, n)
        # Measured about 0.01 m; heights taken at the wrong mount or with pitch sign flipped are off by 0.1 m and more.
        self.assertLess(rms, 0.03, "ramp RMS %.3f m over %d cells" % (rms, n))
        self.assertIsNotNone(pose, "no pose3d")
        self.assertIsNotNone(truth)
        self.assertLess(abs(pose.pose.pose.position.z - truth.pose.pose.position.z), 0.05,
                        "3D pose height %.3f, truth %.3f" % (pose.pose.pose.position.z, truth.pose.pose.position.z))
        # OctoMap: occupied voxels, walls up to their tops.
        self.assertIsNotNone(markers, "no octomap_markers")
        pts = markers.markers[0].points
        self.assertGreater(len(pts), 200)
        self.assertGreater(max(p.z for p in pts), 0.3, "no wall voxels above the floor")
        # The local grid: free and occupied cells, in the robot's odometry frame.
        self.assertIsNotNone(grid, "no local_grid")
        self.assertEqual(grid.header.frame_id, "lurker1/odom")
        self.assertGreater(sum(1 for v in grid.data if v > 65), 20)
        self.assertGreater(sum(1 for v in grid.data if 0 <= v < 35), 500)
        # The bad input was seen, counted and dropped.
        self.assertGreater(injected, 3)
        self.assertTrue(diag, "no elevation_mapper diagnostics")
        self.assertGreater(int(diag.get("scans skipped: no mount transform", "0")), 0, diag)
        self.assertGreater(int(diag.get("bad odometry/IMU messages", "0")), 0, diag)
        self.assertGreater(int(diag.get("beams rejected (NaN, out of range)", "0")), 400, diag)
        self.assertGreater(int(diag.get("scans skipped: out of order", "0")), 0, diag)  # the late scan


if __name__ == "__main__":
    rospy.init_node("elevation_replay_test")
    rostest.rosrun("rescue_test", "elevation_replay", ElevationReplay)
