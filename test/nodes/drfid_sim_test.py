#!/usr/bin/env python3
"""rostest node: DRFID-SLAM in the arena against the paced simulator (its DRFID agents and edge estimators in
lock-step with their tag reads, so that every write happens while the tag is under the agent).

After the run each agent's graph must hold an edge written by the other agent (it came through a tag's memory: the
radio exchange is off), no edge twice; every tag an agent wrote must hold, read back over the simulator's rfid/read,
an image that decodes (magic, version, CRC) and carries that agent's managed entry; and each agent's local
correction (drfid/corrected_graph) must place at least the stated number of tags near their true positions (the
simulator's /sim/tag_drops and the scenario's fixed tag): edges joined in the wrong axes put the responder's tags
metres off."""
import binascii
import struct
import threading
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log

from rescue_msgs.msg import DrfidTagImage, PaceReport, RfidDetection, RfidGraph
from rescue_msgs.srv import ReadTag

from drfid_keys import key  # beside this script

# Bounds on a tag's placement (m): the Zerg's scan matcher is good to a few cm over the arena; the responder's PDR
# misses steps at the start of the walk (0.8 m after 1.5 m seen). An agent's own frame taken for the map's (the bug
# this guards against) puts the responder's second tag 3 m off.
BOUND = {"zerg1": 0.6, "responder1": 1.5}
FIXED_TAGS = {"E0070000000000A1": (1.5, 0.6)}  # the arena scenario's pre-placed tag
AGENTS = ("zerg1", "responder1")


def decode_image(memory, uid):
    """The DRFID tag image (rescue_slam/drfid.h, version 1): (counter, [(from, to, counter, managed)]), or raises
    ValueError saying what is wrong."""
    b = bytes(memory)
    if len(b) < 16 or b[0:2] != b"RD":
        raise ValueError("no DRFID magic")
    if b[2] != 1:
        raise ValueError("version %d" % b[2])
    count, counter = b[3], b[4]
    tag, bitmap, crc = struct.unpack_from("<IHxxH", b, 6)
    end = 16 + 27 * count
    if end > len(b):
        raise ValueError("entry count %d beyond the memory" % count)
    if binascii.crc_hqx(b[0:14] + b[16:end], 0xFFFF) != crc:  # CRC-16/CCITT-FALSE
        raise ValueError("CRC mismatch")
    if tag != key(uid):
        raise ValueError("image of another tag")
    entries = []
    for i in range(count):
        f, t, c = struct.unpack_from("<IIB", b, 16 + 27 * i)
        entries.append((f, t, c, bool(bitmap >> i & 1)))
    return counter, entries


class DrfidSim(unittest.TestCase):
    def test_graph_travels_through_the_tags(self):
        lock = threading.Lock()
        graphs, images, corrected, truth = {}, [], {}, dict(FIXED_TAGS)
        memory = {}  # uid -> [(wall time of the read, bytes)]

        def on_graph(agent, m):
            with lock:
                graphs[agent] = m

        def on_image(agent, m):
            with lock:
                images.append((agent, time.time(), m))
            read_back(agent, m.uid)  # the image is published after its write succeeded: read it while in reach

        def on_drop(m):
            with lock:
                truth[m.uid] = (m.pose.pose.position.x, m.pose.pose.position.y)

        last_corrected = [time.time()]

        def on_corrected(agent, m):
            with lock:
                old = corrected.get(agent)
                if old is None or sorted(n.uid for n in old.nodes) != sorted(n.uid for n in m.nodes):
                    last_corrected[0] = time.time()  # it knows another tag (republished unchanged otherwise)
                corrected[agent] = m

        # The read-back over the agents' own rfid/read: right after each write (the agent publishes its image once
        # the write succeeded) and on every later detection. This node reports its detections on /sim/pace, so the
        # simulator waits for those reads too. Each read is kept with its wall time; a tag is verified by its reads
        # that follow its last write.
        readers = {a: rospy.ServiceProxy("/%s/rfid/read" % a, ReadTag, persistent=False) for a in AGENTS}
        pace = rospy.Publisher("/sim/pace", PaceReport, queue_size=100)

        def read_back(agent, uid):
            try:
                r = readers[agent](uid=uid, offset=0, length=0)
            except rospy.ServiceException:
                return
            if r.success:
                with lock:
                    memory.setdefault(uid, []).append((time.time(), bytes(r.memory.data)))

        def on_detection(agent, m):
            read_back(agent, m.uid)
            pace.publish(PaceReport(header=m.header, node=rospy.get_name(), topic="/%s/rfid/detections" % agent, max_lead=0.0))

        # Warnings of the nodes under test (a simulator that stopped waiting for a consumer, a write given up), to
        # say in a failure what went on.
        warnings = []

        def on_log(m):
            if m.level >= Log.WARN and m.name != rospy.get_name():
                with lock:
                    warnings.append("%s: %s" % (m.name, m.msg))

        rospy.Subscriber("/rosout_agg", Log, on_log, queue_size=200)
        rospy.Subscriber("/sim/tag_drops", RfidDetection, on_drop, queue_size=20)
        for a in AGENTS:
            rospy.Subscriber("/%s/drfid/corrected_graph" % a, RfidGraph, lambda m, a=a: on_corrected(a, m), queue_size=5)
            rospy.Subscriber("/%s/drfid/graph" % a, RfidGraph, lambda m, a=a: on_graph(a, m), queue_size=5)
            rospy.Subscriber("/%s/drfid/tag_image" % a, DrfidTagImage, lambda m, a=a: on_image(a, m), queue_size=50)
            rospy.Subscriber("/%s/rfid/detections" % a, RfidDetection, lambda m, a=a: on_detection(a, m), queue_size=50)
        deadline = time.time() + 100.0
        while time.time() < deadline:
            rospy.sleep(0.5)
            with lock:
                if rospy.Time.now().to_sec() - 1767225600.0 > 19.5:
                    break
        # The scenario's end: the agents still work through what they were sent last (edges follow the reads); the
        # graphs are taken once neither agent's correction learned a tag for 2 s (10 s at most).
        settle = time.time() + 10.0
        while time.time() < settle:
            with lock:
                if time.time() - last_corrected[0] > 2.0:
                    break
            time.sleep(0.2)  # wall time: the simulated clock stops with the scenario
        with lock:
            self.assertIn("zerg1", graphs, "the Zerg's DRFID agent published no graph")
            self.assertIn("responder1", graphs, "the responder's DRFID agent published no graph")
            keys = {a: [(e.from_uid, e.to_uid, e.counter) for e in graphs[a].edges] for a in graphs}
            images, memory = list(images), {u: list(r) for u, r in memory.items()}
        for a in keys:
            self.assertEqual(len(keys[a]), len(set(keys[a])), "%s holds an edge twice" % a)
        # The responder's first tag (dropped at its start) is read later by the Zerg: the Zerg must then know the
        # responder's edge start/responder1 -> that tag, which only the tag's memory could have told it.
        zerg_knows = {e[0] for e in keys["zerg1"]}
        self.assertTrue(any(key(f) == key("start/responder1") for f in zerg_knows),
                        "the Zerg never learned an edge of the responder: %s" % sorted(zerg_knows))
        # Every tag written holds a valid image with the writer's managed entry (read back from the tag itself).
        written = {}
        for agent, t, m in images:
            self.assertLessEqual(len(m.entries), 6, "the DRFID section of a tag (180 bytes) holds at most 6 entries")
            written.setdefault(m.uid, []).append((agent, t, m))
        self.assertGreaterEqual(len(written), 4, "tags written: %s; warnings: %s" % (sorted(written), warnings))
        verified, unread = 0, []
        for uid, writes in written.items():
            last_write = max(t for _, t, _ in writes)
            after = [b for t, b in memory.get(uid, []) if t >= last_write]
            if not after:
                unread.append(uid)  # out of reach before this node's read came through
                continue
            counter, entries = decode_image(after[-1], uid)
            on_tag = {(f, t, c) for f, t, c, is_managed in entries if is_managed}
            # The tag's last writer's managed entry must be on it (an earlier writer's may have been merged away
            # only if the later one read the tag before that write).
            agent, _, m = max(writes, key=lambda w: w[1])
            managed = {(key(e.edge.from_uid), key(e.edge.to_uid), e.edge.counter) for e in m.entries if e.role == e.MANAGED}
            self.assertTrue(managed & on_tag, "tag %s does not hold %s's managed entry: %s" % (uid, agent, entries))
            self.assertGreaterEqual(counter, max(w.counter for _, _, w in writes))
            verified += 1
        rospy.loginfo("drfid_sim: %d tags written, %d read back after their last write (unread: %s)", len(written), verified, unread)
        self.assertGreaterEqual(verified, 4, "only %d written tags read back after their last write; unread: %s" % (verified, unread))
        # Local correction: the tags each agent knows lie near their true positions, and it knows enough of them.
        with lock:
            by_key = {key(u): p for u, p in truth.items()}
            placed = {a: [(n.uid, n.pose.x, n.pose.y) for n in corrected[a].nodes if n.type == 0] for a in corrected}
        minimum = {"zerg1": rospy.get_param("~min_placed_zerg1"), "responder1": rospy.get_param("~min_placed_responder1")}
        for a in AGENTS:
            self.assertIn(a, placed, "%s published no local correction" % a)
            checked = 0
            for uid, x, y in placed[a]:
                t = by_key.get(key(uid))
                if t is None:
                    continue
                checked += 1
                err = ((x - t[0]) ** 2 + (y - t[1]) ** 2) ** 0.5
                self.assertLess(err, BOUND[a], "%s places tag %s at (%.2f, %.2f), truth (%.2f, %.2f); all: %s; truth: %s"
                                % (a, uid, x, y, t[0], t[1], placed[a], truth))
            rospy.loginfo("drfid_sim: %s places %d known tags", a, checked)
            with lock:
                seen = list(warnings)
            self.assertGreaterEqual(checked, minimum[a], "%s placed %d tags: %s; its graph: %s; warnings: %s"
                                    % (a, checked, placed[a], keys.get(a), seen))


if __name__ == "__main__":
    rospy.init_node("drfid_sim_test")
    rostest.rosrun("rescue_test", "drfid_sim", DrfidSim)
