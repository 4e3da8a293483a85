#!/usr/bin/env python3
"""rostest node of explore_sim.test: a Zerg with no route explores the Willow corridor loop by itself. Its commands
must come from its explorer (rescue_explore/LocalExplorer in its manager), no rescue_explore node may subscribe to
the simulator's ground truth (/sim/*), and against the truth (scored here only) it must see a stated area, keep
clear of the walls, release tags by its policy and read them back, and write its visits into the tags' memory."""
import math
import os
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rescue_msgs.msg import RfidDetection

# The scorer the demo report uses (scripts/rescue_report/coverage.py; this file is test/nodes/ in the repository).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "scripts"))
from rescue_report import coverage as area_seen  # noqa: E402

SIM_EPOCH = 1767225600.0


class ExploreSim(unittest.TestCase):
    def test_explores_by_itself(self):
        lock = threading.Lock()
        truth, drops, diag = [], [], {}

        def on_truth(m):
            with lock:
                truth.append((m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y))

        def on_diag(m):
            for s in m.status:
                if s.name.endswith("local explorer"):
                    with lock:
                        diag.update({kv.key: kv.value for kv in s.values})
                        diag["summary"] = s.message

        rospy.Subscriber("/sim/zerg1/ground_truth", Odometry, on_truth, queue_size=200)
        rospy.Subscriber("/sim/tag_drops", RfidDetection, lambda m: drops.append(m.uid), queue_size=50)
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=20)
        duration = rospy.get_param("~duration")
        deadline = time.time() + rospy.get_param("~wall_timeout")
        while time.time() < deadline and rospy.Time.now().to_sec() - SIM_EPOCH < duration - 1.0:
            time.sleep(0.5)
        time.sleep(1.0)

        # Who drives and what the explorer listens to.
        pubs, subs, _ = rosgraph.Master("/explore_sim_test").getSystemState()
        pubs, subs = dict(pubs), dict(subs)
        self.assertIn("/zerg1/manager", pubs.get("/zerg1/cmd_vel", []), "cmd_vel publishers: %s" % pubs.get("/zerg1/cmd_vel"))
        explorers = {"/zerg1/manager"}  # the explorer lives in the robot's manager; its subscriptions are the manager's
        for topic, nodes in subs.items():
            if topic.startswith("/sim/") and explorers & set(nodes):
                self.fail("the robot's manager (with the explorer) subscribes to %s" % topic)

        with lock:
            tr, dr, dg = list(truth), list(drops), dict(diag)
        self.assertGreater(len(tr), 100, "ground truth messages: %d" % len(tr))
        pts, last = [], None
        travelled = 0.0
        for _, x, y in tr:
            if last is not None:
                travelled += math.hypot(x - last[0], y - last[1])
            if last is None or math.hypot(x - pts[-1][0], y - pts[-1][1]) >= 0.25:
                pts.append((x, y))
            last = (x, y)
        world = area_seen.load_map(rospy.get_param("~map"))
        area = area_seen.area_m2(world, area_seen.seen_cells(world, pts))
        clearance = area_seen.min_clearance(world, pts)
        start_area = area_seen.area_m2(world, area_seen.seen_cells(world, pts[:1]))
        rospy.loginfo("explore_sim: %.1f m travelled, %.1f m^2 seen (%.1f from the start), clearance %.2f m, %d tags "
                      "released; explorer: %s", travelled, area, start_area, clearance, len(dr), dg)
        self.assertGreater(travelled, rospy.get_param("~min_travelled"))
        self.assertGreater(area, rospy.get_param("~min_area"), "seen %.1f m^2" % area)
        self.assertGreater(area, 2.0 * start_area, "seen %.1f m^2, %.1f from the start alone" % (area, start_area))
        self.assertGreater(clearance, 0.15, "the robot's centre came %.2f m from a wall" % clearance)
        self.assertGreaterEqual(len(dr), 3, "tags released: %s" % dr)
        self.assertTrue(dg, "no diagnostics from the local explorer")
        self.assertGreaterEqual(int(dg["released tags read back"]), 3, dg)
        self.assertGreater(int(dg["tag memories written"]), 0, dg)
        self.assertEqual(int(dg["malformed grids dropped"]), 0, dg)


if __name__ == "__main__":
    rospy.init_node("explore_sim_test")
    rostest.rosrun("rescue_test", "explore_sim", ExploreSim)
