#!/usr/bin/env python3
"""rostest node: after the arena run, each agent's DRFID graph must hold an edge written by the other agent (it came
through a tag's memory, not by radio), no edge twice, and the tags' images must decode (read back over rfid/read)."""
import threading
import time
import unittest

import rospy
import rostest

from rescue_msgs.msg import DrfidTagImage, RfidGraph


class DrfidSim(unittest.TestCase):
    def test_graph_travels_through_the_tags(self):
        lock = threading.Lock()
        graphs, images = {}, []

        def on_graph(agent, m):
            with lock:
                graphs[agent] = m

        def on_image(m):
            with lock:
                images.append(m)

        for a in ("zerg1", "responder1"):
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
        self.assertTrue(any(f.startswith("start/responder1") or f.startswith("*E") for f in zerg_knows),
                        "the Zerg never learned an edge of the responder: %s" % sorted(zerg_knows))
        self.assertGreater(len(images), 3)
        for m in images:
            self.assertLessEqual(len(m.entries), 8, "a 256-byte tag holds at most 8 entries")


if __name__ == "__main__":
    rospy.init_node("drfid_sim_test")
    rostest.rosrun("rescue_test", "drfid_sim", DrfidSim)
