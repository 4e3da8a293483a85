#!/usr/bin/env python3
"""The victim pipeline on the simulator (victim_sim.test). Asserted:
- the station's registry lists the scenario's victim within 0.8 m of its true position, found by zerg1, with a
  colour and a thermal crop, and no victim at the printed face;
- a corrected trajectory for zerg1 (as RFID-SLAM's station publishes) moves the victim with the robot's corrected
  pose: the same position turned by 90 degrees about the robot puts the victim where that turn takes it, while the
  robots' own estimate (position) stays;
- ReviewVictim confirms it (the next list shows CONFIRMED) and refuses an unknown id with the reason;
- an extractor fed a colour image with camera_info of another size publishes its frames unplaced (NaN centres) and
  says why in diagnostics; a thermal image of the wrong encoding is counted as rejected; the extractor keeps running.
"""
import math
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path
from rescue_msgs.msg import EvidenceFrameArray, VictimList, VictimReport
from rescue_msgs.srv import ReviewVictim, ReviewVictimRequest
from sensor_msgs.msg import CameraInfo, Image


class VictimSim(unittest.TestCase):
    def setUp(self):
        self.lists = []
        self.bad_evidence = []
        self.diag = {}
        rospy.Subscriber("/station/victims", VictimList, self.lists.append, queue_size=5)
        rospy.Subscriber("/bad/victim/evidence", EvidenceFrameArray, self.bad_evidence.append, queue_size=5)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=20)
        self.truth = []
        rospy.Subscriber("/sim/zerg1/ground_truth", Odometry, self.truth.append, queue_size=5)

    def on_diag(self, m):
        for s in m.status:
            self.diag[s.name] = {kv.key: kv.value for kv in s.values}
            self.diag[s.name]["message"] = s.message

    def wait(self, cond, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end and not rospy.is_shutdown():
            if cond():
                return True
            time.sleep(0.2)
        return cond()

    def near(self, v, x, y):
        return math.hypot(v.corrected.point.x - x, v.corrected.point.y - y)

    def test_pipeline(self):
        vx, vy = rospy.get_param("~victim_x"), rospy.get_param("~victim_y")
        px, py = rospy.get_param("~poster_x"), rospy.get_param("~poster_y")

        def found():
            return self.lists and any(self.near(v, vx, vy) < 0.8 for v in self.lists[-1].victims)
        self.assertTrue(self.wait(found, 90.0), "no victim near (%.2f, %.2f): %s" % (
            vx, vy, [(v.corrected.point.x, v.corrected.point.y) for v in (self.lists[-1].victims if self.lists else [])]))
        victims = self.lists[-1].victims
        v = min(victims, key=lambda v: self.near(v, vx, vy))
        self.assertIn("zerg1", v.agents)
        self.assertGreater(v.confidence, 0.5)
        self.assertGreater(len(v.color.data), 0)
        self.assertGreater(len(v.thermal.data), 0)
        self.assertEqual(v.state, VictimReport.PENDING)
        self.assertFalse(any(self.near(w, px, py) < 0.8 for w in victims), "the printed face was taken for a victim")

        # RFID-SLAM says the (standing) robot faced 90 degrees further left than it believed: the victim turns with it.
        self.assertTrue(self.wait(lambda: bool(self.truth), 5.0), "no ground truth of zerg1")
        p = self.truth[-1].pose.pose
        q = p.orientation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z)) + math.pi / 2
        rx, ry = p.position.x, p.position.y
        path = Path()
        path.header.frame_id = "map"
        now = rospy.Time.now()
        for k in range(-120, 121):
            ps = PoseStamped()
            ps.header.stamp = now + rospy.Duration(float(k))
            ps.header.frame_id = "map"
            ps.pose.position.x, ps.pose.position.y = rx, ry
            ps.pose.orientation.z, ps.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            path.poses.append(ps)
        before = (v.corrected.point.x, v.corrected.point.y)
        estimate = (v.position.point.x, v.position.point.y)
        pub = rospy.Publisher("/station/zerg1/corrected_path", Path, queue_size=1, latch=True)
        pub.publish(path)
        want = (rx - (before[1] - ry), ry + (before[0] - rx))  # turned by +90 degrees about the robot

        def turned():
            w = [u for u in self.lists[-1].victims if u.id == v.id]
            return w and math.hypot(w[0].corrected.point.x - want[0], w[0].corrected.point.y - want[1]) < 0.15
        self.assertTrue(self.wait(turned, 10.0), "victim not moved to (%.2f, %.2f) with the corrected trajectory: %s" % (
            want[0], want[1], [(u.corrected.point.x, u.corrected.point.y) for u in self.lists[-1].victims if u.id == v.id]))
        w = [u for u in self.lists[-1].victims if u.id == v.id][0]
        self.assertAlmostEqual(w.position.point.x, estimate[0], delta=0.3)
        self.assertAlmostEqual(w.position.point.y, estimate[1], delta=0.3)
        key = "detections placed along a corrected trajectory"

        def placed():
            return any(not d.get(key, "0 of").startswith("0 of") for k, d in self.diag.items() if "victim registry" in k)
        self.assertTrue(self.wait(placed, 5.0), [d for k, d in self.diag.items() if "victim registry" in k])

        rospy.wait_for_service("/station/review_victim", 10.0)
        review = rospy.ServiceProxy("/station/review_victim", ReviewVictim)
        r = review(ReviewVictimRequest(agent="", id=v.id, action=ReviewVictimRequest.CONFIRM, note="seen moving"))
        self.assertTrue(r.success, r.message)
        self.assertEqual(r.report.state, VictimReport.CONFIRMED)
        n = len(self.lists)
        self.assertTrue(self.wait(lambda: len(self.lists) > n, 10.0))
        self.assertEqual([w.state for w in self.lists[-1].victims if w.id == v.id], [VictimReport.CONFIRMED])
        r = review(ReviewVictimRequest(agent="", id=999, action=ReviewVictimRequest.DISCARD, note=""))
        self.assertFalse(r.success)
        self.assertIn("no victim with id 999", r.message)

    def test_bad_input(self):
        color = rospy.Publisher("/bad/camera_color/image_raw", Image, queue_size=2)
        thermal = rospy.Publisher("/bad/camera_thermal/image_raw", Image, queue_size=2)
        info = rospy.Publisher("/bad/camera_color/camera_info", CameraInfo, queue_size=2, latch=True)
        time.sleep(2.0)
        ci = CameraInfo(width=640, height=480)  # the images are 320 x 240
        ci.K = [277.0, 0, 320.0, 0, 277.0, 240.0, 0, 0, 1]
        info.publish(ci)
        img = np.full((240, 320, 3), 90, np.uint8)
        img[100:140, 100:130] = (120, 165, 225)  # skin
        bad_thermal = Image(width=160, height=120, encoding="rgb8", step=480, data=bytes(160 * 120 * 3))
        for _ in range(40):
            stamp = rospy.Time.now()
            m = Image(width=320, height=240, encoding="bgr8", step=960, data=img.tobytes())
            m.header.stamp = stamp
            m.header.frame_id = "bad_camera"
            bad_thermal.header.stamp = stamp
            thermal.publish(bad_thermal)
            color.publish(m)
            time.sleep(0.1)
            if self.bad_evidence and any("evidence_extractor" in k and "bad/" in k for k in self.diag):
                break
        self.assertTrue(self.wait(lambda: bool(self.bad_evidence), 10.0), "the extractor published nothing")
        frames = [f for a in self.bad_evidence for f in a.frames]
        self.assertTrue(frames, "the skin patch gave no frame")
        self.assertTrue(all(math.isnan(f.center.x) for f in frames), "frames were placed without a valid camera")

        def key():
            return [k for k in self.diag if "bad/" in k and "evidence" in k]
        self.assertTrue(self.wait(lambda: key() and "camera_info is for 640x480" in self.diag[key()[0]].get(
            "last placement problem", ""), 10.0), self.diag)
        d = self.diag[key()[0]]
        self.assertGreater(int(d["thermal images rejected (encoding)"]), 0)


if __name__ == "__main__":
    rospy.init_node("victim_sim_test")
    rostest.rosrun("rescue_victim", "victim_sim", VictimSim, sys.argv)
