#!/usr/bin/env python3
"""rostest node of command_post.test: a wearable's batch (a short walk, a "victim found" 3 m east of the responder,
a tag read) arrives on ROS: the fixes as a ResponderTrack and a map-frame Path, the report as a RescueWaypoint and a
red marker where the report puts the victim; an invalid batch is refused and publishes nothing; a retry publishes
nothing again; the tag read becomes responder1's first RFID-SLAM edge, from its entry pose, in its odom frame."""
import os
import tempfile
import threading
import time
import unittest

import rospy
import rostest
import yaml
from nav_msgs.msg import Path
from visualization_msgs.msg import MarkerArray

from rescue_command.geo import MapFrame
from rescue_command.wearable import Wearable, WearableOptions, gpx_document, victim_found
from rescue_msgs.msg import RescueWaypoint, ResponderTrack, RfidEdge


class CommandPost(unittest.TestCase):
    def test_batches_reach_ros_in_the_map_frame(self):
        with open(rospy.get_param("~team_file")) as f:
            frame = MapFrame.from_origin(yaml.safe_load(f)["geo_origin"])
        with open(rospy.get_param("~devices_file")) as f:
            token = [d for d in yaml.safe_load(f)["devices"] if d["agent"] == "responder1"][0]["token"]
        lock = threading.Lock()
        got = {"track": [], "path": [], "wpt": [], "markers": []}

        def keep(key):
            return lambda m: (lock.acquire(), got[key].append(m), lock.release())
        rospy.Subscriber("/station/responders/responder1/track", ResponderTrack, keep("track"))
        rospy.Subscriber("/station/responders/responder1/gpx_path", Path, keep("path"))
        rospy.Subscriber("/station/responders/waypoints", RescueWaypoint, keep("wpt"))
        rospy.Subscriber("/station/responders/markers", MarkerArray, keep("markers"))
        got["edges"] = []
        rospy.Subscriber("/responder1/rfid/edges", RfidEdge, keep("edges"))
        deadline = time.time() + 20
        while not rospy.has_param("/station/command_post/url") and time.time() < deadline:
            time.sleep(0.1)
        url = rospy.get_param("/station/command_post/url")
        time.sleep(1.0)  # the subscriptions connect
        w = Wearable(WearableOptions(server=url, token=token, device="vest-responder1",
                                     queue=os.path.join(tempfile.mkdtemp(), "q.db")), log=rospy.loginfo)
        t0 = 1797847200.0
        pts = [(t0 + i, *frame.to_wgs84(10.0, 5.0 + i), None) for i in range(5)]
        lat, lon = frame.to_wgs84(10.0, 9.0)
        tag = dict(t=t0 + 4.5, lat=lat, lon=lon, name="tag", report=dict(rfids=[dict(ids=["81985529216486895"])]))
        w.enqueue(gpx_document("responder1", pts, [victim_found(t0 + 4, lat, lon, "responder1", proximity=3,
                                                                bearing=90), tag]))
        self.assertTrue(w.flush(deadline=time.time() + 10))
        deadline = time.time() + 10
        while time.time() < deadline:
            with lock:
                if got["track"] and got["path"] and len(got["wpt"]) == 2 and got["markers"]:
                    break
            time.sleep(0.1)
        with lock:
            self.assertEqual(len(got["track"]), 1)
            self.assertEqual(len(got["track"][0].points), 5)
            self.assertAlmostEqual(got["track"][0].points[0].header.stamp.to_sec(), t0, places=3)
            path = got["path"][-1]
            self.assertEqual(path.header.frame_id, "map")
            self.assertEqual([round(p.pose.position.y, 3) for p in path.poses], [5.0, 6.0, 7.0, 8.0, 9.0])
            self.assertAlmostEqual(path.poses[0].pose.position.x, 10.0, places=3)
            victim = got["wpt"][0]
            self.assertEqual(victim.name, "civFound")
            self.assertEqual((victim.victims[0].proximity, victim.victims[0].bearing), (3, 90))
            self.assertEqual(victim.victims[0].depth, -1)  # absent
            self.assertEqual(got["wpt"][1].rfids[0].ids, ["81985529216486895"])
            reds = [m for m in got["markers"][-1].markers if m.ns == "victims"]
            self.assertEqual(len(reds), 1)
            self.assertAlmostEqual(reds[0].pose.position.x, 13.0, places=2)  # 3 m east of the waypoint
            self.assertAlmostEqual(reds[0].pose.position.y, 9.0, places=2)
            n_wpt, n_track = len(got["wpt"]), len(got["track"])
            # The edge: from the entry (18.72, 12.08) facing north to the read at (10, 9) in the map, i.e. in
            # responder1's odom frame (x ahead = north, y left = west): (12.08 - 9 ... ) = (-3.08, 8.72).
            self.assertEqual(len(got["edges"]), 1)
            e = got["edges"][0]
            self.assertEqual((e.from_uid, e.to_uid), ("start/responder1", "0123456789ABCDEF"))
            self.assertAlmostEqual(e.displacement.x, -3.08, places=2)
            self.assertAlmostEqual(e.displacement.y, 8.72, places=2)
            self.assertAlmostEqual(e.t_to.to_sec(), t0 + 4.5, places=3)
            self.assertGreater(e.covariance[0], 0.01)
        # Refused (a waypoint in Freiburg, outside the mission area) and retried: nothing more on ROS.
        w.enqueue(gpx_document("responder1", [], [victim_found(t0 + 9, 47.99, 7.85, "responder1")]))
        w.flush(deadline=time.time() + 10)
        self.assertEqual(w.rejected()[0][1], 422)
        body = gpx_document("responder1", [(t0 + 5 + i, *frame.to_wgs84(10.0, 10.0 + i), None) for i in range(5)], [])
        b = w.enqueue(body)
        w.flush(deadline=time.time() + 10)
        w._db.execute("INSERT INTO outbox (batch_id, created, body) VALUES (?, ?, ?)", (b, time.time(), body))
        w.flush(deadline=time.time() + 10)
        self.assertTrue(w.acknowledged()[-1][1].get("duplicate"))
        time.sleep(1.0)
        with lock:
            self.assertEqual(len(got["wpt"]), n_wpt)
            self.assertEqual(len(got["track"]), n_track + 1)  # the new batch once, its retry not again


if __name__ == "__main__":
    rospy.init_node("command_post_test")
    rostest.rosrun("rescue_command", "command_post", CommandPost)
