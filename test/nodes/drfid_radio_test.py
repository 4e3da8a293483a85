#!/usr/bin/env python3
"""rostest node: with the radio exchange on and tag memory off, the Zerg's DRFID graph must hold every entry the
responder's held a few seconds earlier (and the other way round), each only once, and each must hold entries of the
other's own chain (from the other's start): only the radio can have carried them."""
import threading
import time
import unittest

import rospy
import rostest

from rescue_msgs.msg import RfidGraph

from drfid_keys import key  # beside this script


class DrfidRadio(unittest.TestCase):
    def test_entries_are_shared_by_radio(self):
        lock = threading.Lock()
        history = {"zerg1": [], "responder1": []}

        def on_graph(agent, m):
            with lock:
                history[agent].append((time.time(), {(e.from_uid, e.to_uid, e.counter) for e in m.edges},
                                       len(m.edges)))

        for a in history:
            rospy.Subscriber("/%s/drfid/graph" % a, RfidGraph, lambda m, a=a: on_graph(a, m), queue_size=20)
        deadline = time.time() + 75.0
        while time.time() < deadline and rospy.Time.now().to_sec() - 1767225600.0 < 19.0:
            time.sleep(0.5)
        time.sleep(5.0)  # two exchange periods after the last tag
        end = time.time()

        def norm(ks):  # placeholders ("*XXXXXXXX") name tags by key
            return {(key(f), key(t), c) for f, t, c in ks}
        with lock:
            for a, b in (("zerg1", "responder1"), ("responder1", "zerg1")):
                self.assertTrue(history[a] and history[b], "no DRFID graph from %s or %s" % (a, b))
                now = history[a][-1][1]
                self.assertEqual(len(now), history[a][-1][2], "%s holds an entry twice" % a)
                # Some entry of b's chain starts at b's start: a cannot have measured it.
                self.assertTrue(any(f == key("start/" + b) for f, _, _ in norm(now)),
                                "%s holds no entry of %s's chain: %s" % (a, b, sorted(norm(now))))
                older = [h for h in history[b] if h[0] < end - 4.5 and h[1]]
                self.assertTrue(older, "%s published no entries 4.5 s before the end" % b)
                known_then = older[-1][1]
                self.assertTrue(norm(known_then) <= norm(now), "%s misses %s" % (a, sorted(norm(known_then) - norm(now))))


if __name__ == "__main__":
    rospy.init_node("drfid_radio_test")
    rostest.rosrun("rescue_test", "drfid_radio", DrfidRadio)
