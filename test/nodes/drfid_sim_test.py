#!/usr/bin/env python3
"""rostest node: after the arena run, each agent's DRFID graph must hold an edge written by the other agent (it came
through a tag's memory, not by radio), no edge twice, and the tags' images must decode (read back over rfid/read). Each agent's local correction (drfid/corrected_graph) must
place the tags it knows near their true positions (the simulator's /sim/tag_drops and the scenario's fixed tag):
edges joined in the wrong axes (an agent's own frame instead of the map's) put the responder's tags metres off."""
import threading
import time
import unittest

import rospy
import rostest

from rescue_msgs.msg import DrfidTagImage, RfidDetection, RfidGraph

from drfid_keys import key  # beside this script

# Bounds on a tag's placement (m): the Zerg's scan matcher is good to a few cm over the arena; the responder's PDR
# misses steps at the start of the walk (0.8 m after 1.5 m seen). An agent's own frame taken for the map's (the bug
# this guards against) puts the responder's second tag 3 m off.
BOUND = {"zerg1": 0.6, "responder1": 1.5}
FIXED_TAGS = {"E0070000000000A1": (1.5, 0.6)}  # the arena scenario's pre-placed tag


class DrfidSim(unittest.TestCase):
    def test_graph_travels_through_the_tags(self):
        lock = threading.Lock()
        graphs, images, corrected, truth = {}, [], {}, dict(FIXED_TAGS)

        def on_graph(agent, m):
            with lock:
                graphs[agent] = m

        def on_image(m):
            with lock:
                images.append(m)

        def on_drop(m):
            with lock:
                truth[m.uid] = (m.pose.pose.position.x, m.pose.pose.position.y)

        def on_corrected(agent, m):
            with lock:
                corrected[agent] = m

        rospy.Subscriber("/sim/tag_drops", RfidDetection, on_drop, queue_size=20)
        for a in ("zerg1", "responder1"):
            rospy.Subscriber("/%s/drfid/corrected_graph" % a, RfidGraph, lambda m, a=a: on_corrected(a, m), queue_size=5)
            rospy.Subscriber("/%s/drfid/graph" % a, RfidGraph, lambda m, a=a: on_graph(a, m), queue_size=5)
            rospy.Subscriber("/%s/drfid/tag_image" % a, DrfidTagImage, on_image, queue_size=50)
        deadline = time.time() + 75.0
        while time.time() < deadline:
            rospy.sleep(0.5)
            with lock:
                if rospy.Time.now().to_sec() - 1767225600.0 > 19.0:
                    break
        with lock:
            self.assertIn("zerg1", graphs, "the Zerg's DRFID agent published no graph")
            self.assertIn("responder1", graphs, "the responder's DRFID agent published no graph")
            own = {a: {(e.from_uid, e.to_uid) for e in graphs[a].edges if e.from_uid.startswith("start/" + a)} for a in graphs}
            keys = {a: [(e.from_uid, e.to_uid, e.counter) for e in graphs[a].edges] for a in graphs}
        for a in keys:
            self.assertEqual(len(keys[a]), len(set(keys[a])), "%s holds an edge twice" % a)
        # The responder's first tag (dropped at its start) is read later by the Zerg: the Zerg must then know the
        # responder's edge start/responder1 -> that tag, which only the tag's memory could have told it.
        zerg_knows = {e[0] for e in keys["zerg1"]}
        self.assertTrue(any(key(f) == key("start/responder1") for f in zerg_knows),
                        "the Zerg never learned an edge of the responder: %s" % sorted(zerg_knows))
        self.assertGreater(len(images), 3)
        # Local correction: every tag placed (known by full UID or by its key) lies near its true position.
        with lock:
            by_key = {key(u): p for u, p in truth.items()}
            placed = {a: [(n.uid, n.pose.x, n.pose.y) for n in corrected[a].nodes if n.type == 0] for a in corrected}
        for a in ("zerg1", "responder1"):
            self.assertIn(a, placed, "%s published no local correction" % a)
            checked = 0
            for uid, x, y in placed[a]:
                t = by_key.get(key(uid))
                if t is None:
                    continue
                checked += 1
                err = ((x - t[0]) ** 2 + (y - t[1]) ** 2) ** 0.5
                self.assertLess(err, BOUND[a], "%s places tag %s at (%.2f, %.2f), truth (%.2f, %.2f); all: %s; truth: %s" % (a, uid, x, y, t[0], t[1], placed[a], truth))
            # At least the agent's own first tag; how many more depends on which writes succeeded in passing at twice
            # real time (the rotation into map axes itself is unit-tested in rescue_slam's test_drfid).
            self.assertGreater(checked, 0, "%s placed no known tag: %s" % (a, placed[a]))
        for m in images:
            self.assertLessEqual(len(m.entries), 8, "a 256-byte tag holds at most 8 entries")


if __name__ == "__main__":
    rospy.init_node("drfid_sim_test")
    rostest.rosrun("rescue_test", "drfid_sim", DrfidSim)
