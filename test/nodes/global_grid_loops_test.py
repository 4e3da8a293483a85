#!/usr/bin/env python3
"""The station's GlobalGrid nodelet with laser loop closure, fed a robot that drives a corridor loop one and a quarter
times around a block in a synthetic building (scans ray-cast here), its odometry drifting 0.4 deg per metre and its
"corrected path" right on the whole but wobbling around the truth (up to 0.4 m and 3 deg, slowly along the path: what
RFID-SLAM's corrections between tags leave). Asserted:

- the loop closure ran and kept loop edges (its diagnostics);
- the grid it renders matches the true building better than the one without loop closure (saved beside it), in
  precision and recall (rescue_report.map_quality within one cell), and its precision reaches 0.6;
- bad scans (all NaN, all inf, too few points) among the good ones stop nothing: the renders go on;
- ~close_loops (the mission's end) runs one over every keyframe at once, the loop-closed keyframe path it publishes
  lies nearer the truth than the corrected path, and the kept loop edges are saved beside the grid.
"""
import bisect
import math
import os
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, TransformStamped
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Trigger

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
from rescue_report.map_quality import map_quality  # noqa: E402


def boxes():
    """Walls as segments: the outer walls, the block, and pillars and recesses so that places differ."""
    out = []
    for x0, y0, x1, y1 in [(0, 0, 20, 12), (4, 4, 16, 8), (7, 0, 7.6, 1.2), (12, 0, 12.4, 0.6), (19, 5, 20, 5.5),
                           (19.3, 9, 20, 10.5), (9, 11, 10.5, 12), (3.2, 11.4, 3.6, 12), (0, 6.5, 0.8, 7.0),
                           (0, 2, 0.4, 3.5), (10, 3.4, 11, 4), (16, 6, 16.5, 6.4), (6, 8, 6.3, 8.8), (3.5, 5, 4, 5.6)]:
        out += [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))]
    return np.array(out, dtype=float)  # (n, 2, 2)


WALLS = boxes()


def cast(pose, n=181, max_range=5.6):
    a = pose[2] - math.pi / 2 + np.arange(n) * (math.pi / (n - 1))
    d = np.stack([np.cos(a), np.sin(a)], 1)  # (n, 2)
    p0, e = WALLS[:, 0, :], WALLS[:, 1, :] - WALLS[:, 0, :]
    q = p0[None, :, :] - np.array(pose[:2])[None, None, :]
    den = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (q[..., 0] * e[None, :, 1] - q[..., 1] * e[None, :, 0]) / den
        u = (q[..., 0] * d[:, None, 1] - q[..., 1] * d[:, None, 0]) / den
    t = np.where((np.abs(den) > 1e-12) & (t > 0) & (u >= 0) & (u <= 1), t, np.inf)
    r = t.min(1)
    return np.where(r < max_range, r, np.inf)


def loop_path(laps=1.25, step=0.1):
    corners = [(2, 2), (18, 2), (18, 10), (2, 10)]
    out = []
    for leg in range(int(round(4 * laps))):
        a, b = np.array(corners[leg % 4], float), np.array(corners[(leg + 1) % 4], float)
        heading = math.atan2(b[1] - a[1], b[0] - a[0])
        if out:
            frm = out[-1][2]
            turn = math.atan2(math.sin(heading - frm), math.cos(heading - frm))
            out += [(a[0], a[1], frm + turn * k / 9.0) for k in range(1, 10)]
        n = int(round(np.linalg.norm(b - a) / step))
        out += [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n, heading) for k in range(n)]
    return out


def drifting(truth, deg_per_m=0.4):
    odo = [truth[0]]
    for p, q in zip(truth, truth[1:]):
        c, s = math.cos(p[2]), math.sin(p[2])
        dx, dy = q[0] - p[0], q[1] - p[1]
        lx, ly, dth = c * dx + s * dy, -s * dx + c * dy, q[2] - p[2]
        dth += math.radians(deg_per_m) * math.hypot(lx, ly)
        o = odo[-1]
        c, s = math.cos(o[2]), math.sin(o[2])
        odo.append((o[0] + c * lx - s * ly, o[1] + s * lx + c * ly, o[2] + dth))
    return odo


def wobbling(truth):
    """The truth with a smooth error along the path (m of travel s): a corrected path between its tags, which begins
    at the known start pose as RFID-SLAM's does and strays from the truth about as far as the odometry's covariance
    says (0.06 m/sqrt(m), up to 0.4 m)."""
    out, s = [], 0.0
    for i, p in enumerate(truth):
        if i:
            s += math.hypot(p[0] - truth[i - 1][0], p[1] - truth[i - 1][1])
        a = min(0.4, 0.06 * math.sqrt(s))
        out.append((p[0] + a * math.sin(s / 3.0), p[1] + a * math.cos(s / 4.0),
                    p[2] + math.radians(3.0) * math.sin(s / 5.0)))
    return out


def write_truth(prefix, resolution=0.05):
    """The true building as a map_server map (walls rasterised along each segment)."""
    from PIL import Image
    w, h = int(20.4 / resolution), int(12.4 / resolution)
    img = np.full((h, w), 254, dtype=np.uint8)
    for (x0, y0), (x1, y1) in WALLS:
        n = int(max(abs(x1 - x0), abs(y1 - y0)) / (resolution / 4)) + 1
        for k in range(n + 1):
            x, y = x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n
            ix, iy = min(w - 1, int((x + 0.2) / resolution)), min(h - 1, int((y + 0.2) / resolution))
            img[h - 1 - iy, ix] = 0
    Image.fromarray(img).save(prefix + ".pgm")
    with open(prefix + ".yaml", "w") as f:
        f.write("image: %s.pgm\nresolution: %g\norigin: [-0.2, -0.2, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
                "free_thresh: 0.196\n" % (os.path.basename(prefix), resolution))
    return prefix + ".yaml"


class GlobalGridLoops(unittest.TestCase):
    def test_loop_closure_straightens_the_grid(self):
        prefix = rospy.get_param("~save_prefix")
        os.makedirs(os.path.dirname(prefix), exist_ok=True)
        diag = {}

        def on_diag(m):
            for st in m.status:
                if "global grid" in st.name:
                    diag.update({kv.key: kv.value for kv in st.values})
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag)
        grids = []
        rospy.Subscriber("/global_grid", OccupancyGrid, lambda m: grids.append(m.header.stamp))
        loop_paths = []
        rospy.Subscriber("/zerg1/loop_closed_path", Path, loop_paths.append)
        scan_pub = rospy.Publisher("/zerg1/scan", LaserScan, queue_size=50)
        path_pub = rospy.Publisher("/station/zerg1/corrected_path", Path, queue_size=2, latch=True)
        odom_pub = rospy.Publisher("/zerg1/odom", Odometry, queue_size=50)
        tf = tf2_ros.TransformBroadcaster()
        rospy.sleep(1.0)
        truth = loop_path()
        odo = drifting(truth)
        corrected = wobbling(truth)
        path = Path()
        path.header.frame_id = "map"
        rate = rospy.Rate(40.0)
        for i, (p, o, c) in enumerate(zip(truth, odo, corrected)):
            stamp = rospy.Time.now()
            t = TransformStamped()
            t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, "zerg1/odom", "zerg1/base_link"
            t.transform.translation.x, t.transform.translation.y = o[0], o[1]
            t.transform.rotation.z, t.transform.rotation.w = math.sin(o[2] / 2), math.cos(o[2] / 2)
            tf.sendTransform(t)
            # The odometry with its covariance, accumulated per axis as the stack's trackers publish it (0.05 m/sqrt(m),
            # 0.02 rad/sqrt(m)): the loop closure's path edges take their covariance from it, its priors their sigma.
            od = Odometry()
            od.header.stamp, od.header.frame_id, od.child_frame_id = stamp, "zerg1/odom", "zerg1/base_link"
            od.pose.pose.position.x, od.pose.pose.position.y = o[0], o[1]
            od.pose.pose.orientation = t.transform.rotation
            travelled = 0.1 * i
            cov = [0.0] * 36
            cov[0] = cov[7] = 0.05 ** 2 * travelled
            cov[35] = 0.02 ** 2 * travelled
            od.pose.covariance = cov
            odom_pub.publish(od)
            ps = PoseStamped()
            ps.header.stamp, ps.header.frame_id = stamp, "map"
            ps.pose.position.x, ps.pose.position.y = c[0], c[1]
            ps.pose.orientation.z, ps.pose.orientation.w = math.sin(c[2] / 2), math.cos(c[2] / 2)
            path.poses.append(ps)
            s = LaserScan()
            s.header.stamp, s.header.frame_id = stamp, "zerg1/base_link"
            s.angle_min, s.angle_max, s.angle_increment = -math.pi / 2, math.pi / 2, math.pi / 180
            s.range_min, s.range_max = 0.05, 5.6
            r = cast(p)
            if i % 97 == 50:
                r[:] = np.nan  # bad scans among the good: all NaN, all inf, a handful of points
            elif i % 97 == 51:
                r[:] = np.inf
            elif i % 97 == 52:
                r[10:] = np.inf
            s.ranges = [float(x) for x in r]
            rospy.sleep(0.005)  # the transform first
            scan_pub.publish(s)
            if i % 20 == 0:
                path.header.stamp = stamp
                path_pub.publish(path)
            rate.sleep()
        path.header.stamp = rospy.Time.now()
        path_pub.publish(path)
        # A loop-closure run that began after the drive (one under way now may have started before the last
        # keyframes: on a loaded machine a run takes seconds), then a render with its result.
        end = time.monotonic() + 120.0

        def runs():
            return int(diag.get("loop closure runs", "0"))
        time.sleep(1.5)  # the diagnostics of the moment the drive ended
        start_runs = runs()
        while time.monotonic() < end and runs() < start_runs + 2:
            time.sleep(0.5)
        self.assertGreaterEqual(runs(), start_runs + 2, "no loop-closure run after the drive: %s" % diag)
        n = len(grids)
        while time.monotonic() < end and len(grids) < n + 2:
            time.sleep(0.5)
        self.assertGreaterEqual(len(grids), n + 2, "no render after the loop closure")
        kept = int(diag.get("loop edges kept", "0"))
        self.assertGreater(int(diag.get("path edges from the odometry's covariance", "0")), 100, diag)
        self.assertGreaterEqual(kept, 5, diag)
        truth_map = write_truth(prefix + "_truth")
        looped = map_quality(prefix + ".yaml", truth_map, 1)
        plain = map_quality(prefix + "_without_loops.yaml", truth_map, 1)
        rospy.loginfo("global grid with loop closure: precision %.3f recall %.3f; without: %.3f %.3f; %d loops kept",
                      looped["precision"], looped["recall"], plain["precision"], plain["recall"], kept)
        why = "with loops %s, without %s; diagnostics %s" % (looped, plain, diag)
        self.assertGreater(looped["precision"], plain["precision"] + 0.1, why)
        self.assertGreater(looped["recall"], plain["recall"], why)
        self.assertGreater(looped["precision"], 0.6, why)
        # The mission's end: ~close_loops runs one over every keyframe now and renders with it; the loop-closed
        # keyframe path is nearer the truth than the corrected path it started from, and the kept loop edges are saved.
        rospy.wait_for_service("/global_grid/close_loops", 10.0)
        before = len(loop_paths)
        answer = rospy.ServiceProxy("/global_grid/close_loops", Trigger)()
        self.assertTrue(answer.success, answer.message)
        self.assertIn("kept", answer.message)
        end = time.monotonic() + 10.0
        while time.monotonic() < end and len(loop_paths) <= before:
            time.sleep(0.2)
        self.assertGreater(len(loop_paths), before, "no loop_closed_path after close_loops")
        poses = loop_paths[-1].poses
        self.assertGreater(len(poses), 100)
        stamps = [p.header.stamp.to_sec() for p in path.poses]  # step k's stamp (truth[k], corrected[k])
        looped_err, corrected_err = [], []
        for ps in poses:
            k = min(bisect.bisect_left(stamps, ps.header.stamp.to_sec() - 1e-6), len(stamps) - 1)
            looped_err.append(math.hypot(ps.pose.position.x - truth[k][0], ps.pose.position.y - truth[k][1]))
            corrected_err.append(math.hypot(corrected[k][0] - truth[k][0], corrected[k][1] - truth[k][1]))
        looped_rms, corrected_rms = [math.sqrt(np.mean(np.square(e))) for e in (looped_err, corrected_err)]
        rospy.loginfo("close_loops: %s; keyframe path RMS %.3f m, corrected path %.3f m", answer.message, looped_rms,
                      corrected_rms)
        self.assertLess(looped_rms, 0.7 * corrected_rms, answer.message)
        with open(prefix + "_loop_edges.csv") as f:
            rows = f.read().splitlines()
        self.assertEqual(rows[0].split(",")[:4], ["from_robot", "from_stamp", "to_robot", "to_stamp"])
        self.assertGreaterEqual(len(rows) - 1, 5)


if __name__ == "__main__":
    rospy.init_node("global_grid_loops_test")
    rostest.rosrun("rescue_test", "global_grid_loops", GlobalGridLoops, sys.argv)
