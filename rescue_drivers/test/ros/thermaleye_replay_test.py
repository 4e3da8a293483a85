#!/usr/bin/env python3
"""rostest node of thermaleye_replay.test: writes a grabber's recording (720x576 colour frames, the frame number in
the column of a bright square, every fifth frame a uniform blue "no signal" frame), then checks what the driver
publishes: 160x120 mono8 with the calibration's camera model, only numbered frames, the no-signal frames counted;
the recording is moved away for 2 s (a vanished source) and the driver reopens it."""
import os
import shutil
import threading
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import CameraInfo, Image

DIR = "/tmp/rescue_drivers_test_thermal"
FRAMES = 40


def write_recording():
    tmp = DIR + ".tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    for k in range(FRAMES):
        if k % 5 == 4:
            img = np.zeros((576, 720, 3), np.uint8)
            img[:, :] = (255, 0, 0)  # the grabber's blue screen
        else:
            img = np.full((576, 720, 3), 40, np.uint8)
            col = 36 * (k % 20)
            img[100:172, col:col + 36] = 220
        cv2.imwrite(os.path.join(tmp, "frame_%04d.png" % k), img)
    shutil.rmtree(DIR, ignore_errors=True)
    os.rename(tmp, DIR)


class ThermalEyeReplay(unittest.TestCase):
    def test_replay(self):
        lock = threading.Lock()
        images, infos, diag = [], [], {}

        def on_image(m):
            with lock:
                images.append((time.time(), m))

        def on_info(m):
            with lock:
                infos.append(m)

        def on_diag(m):
            with lock:
                for s in m.status:
                    if "thermaleye" in s.name:
                        diag.update({kv.key: kv.value for kv in s.values})

        image_sub = rospy.Subscriber("/camera_thermal/image_raw", Image, on_image, queue_size=200)
        info_sub = rospy.Subscriber("/camera_thermal/camera_info", CameraInfo, on_info, queue_size=200)
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=20)
        # Both connected before the first frame: otherwise a first camera_info can come in while its image went out
        # before the image subscription connected (seen once in a CI rehearsal: "a camera_info without its image").
        deadline = time.time() + 10.0
        while time.time() < deadline and (image_sub.get_num_connections() < 1 or info_sub.get_num_connections() < 1):
            time.sleep(0.05)
        write_recording()
        deadline = time.time() + 20
        while time.time() < deadline and len(images) < 60:
            time.sleep(0.1)
        self.assertGreaterEqual(len(images), 60, "only %d images in 20 s" % len(images))

        shutil.move(DIR, DIR + ".away")
        time.sleep(2.0)
        t_back = time.time()
        shutil.move(DIR + ".away", DIR)
        time.sleep(4.0)
        time.sleep(1.2)
        with lock:
            got, info, d = list(images), list(infos), dict(diag)

        self.assertTrue(any(t > t_back + 0.5 for t, _ in got), "no images after the source came back")
        for _, m in got:
            self.assertEqual((m.width, m.height, m.encoding), (160, 120, "mono8"))
            self.assertEqual(m.header.frame_id, "camera_thermal")
            a = np.frombuffer(m.data, np.uint8).reshape(120, 160)
            self.assertGreater(float(a.std()), 2.0, "a no-signal frame was published")
            col = int(np.argmax(a[30])) // 8
            self.assertTrue(col % 5 != 4, "frame %d is a no-signal frame" % col)
            self.assertGreater(int(a[30, 8 * col + 4]), 180)
            self.assertLess(int(a[100, 8 * col + 4]), 60)
        stamps = [m.header.stamp for _, m in got]
        self.assertEqual(stamps, sorted(stamps))
        # One camera_info per image, same stamp (the two topics arrive separately: the last pair may be half in).
        self.assertLessEqual(abs(len(info) - len(got)), 2)
        image_stamps = set(stamps)
        # Every camera_info has its image: the snapshot may hold the newest pair's camera_info before its image has
        # come in, so the images are taken again a moment later (every info of the snapshot checked, none skipped).
        time.sleep(0.5)
        with lock:
            image_stamps |= {m.header.stamp for _, m in images}
        self.assertTrue(all(i.header.stamp in image_stamps for i in info), "a camera_info without its image")
        self.assertAlmostEqual(info[0].K[0], 171.561, places=3)
        self.assertAlmostEqual(info[0].K[4], 179.321, places=3)
        # The two subscriptions connect separately: the first camera_info belongs to one of the first images.
        self.assertIn(info[0].header.stamp, [m.header.stamp for _, m in got[:3]])
        self.assertGreaterEqual(int(d.get("frames dropped: no signal", 0)), 5, d)
        self.assertGreaterEqual(int(d.get("source lost", 0)) + int(d.get("source opened", 0)), 3, d)
        self.assertEqual(d.get("calibration"), rospy.get_param("/thermaleye/calibration_file"), d)


if __name__ == "__main__":
    rospy.init_node("thermaleye_replay_test")
    rostest.rosrun("rescue_drivers", "thermaleye_replay", ThermalEyeReplay)
