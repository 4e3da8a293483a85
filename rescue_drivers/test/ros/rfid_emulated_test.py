#!/usr/bin/env python3
"""rostest node of rfid_emulated.test: the driver's detections name the emulator's tags; 256 bytes written through
rfid/write read back identical through rfid/read, the other tag untouched, an absent tag refused; under corrupt
replies, garbage, silence and unplugging no service call ever returns wrong data (it succeeds with the right bytes
or fails with a message) and detections resume."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from std_msgs.msg import String

from rescue_msgs.msg import RfidDetection
from rescue_msgs.srv import ReadTag, WriteTag

A, B = "E007000100000001", "E007000300000001"


class RfidEmulated(unittest.TestCase):
    def test_inventory_memory_and_faults(self):
        lock = threading.Lock()
        seen, diag = [], {}

        def on_det(m):
            with lock:
                seen.append((time.time(), m.uid, m.agent))

        def on_diag(m):
            with lock:
                for s in m.status:
                    if "rfid_reader" in s.name:
                        diag.update({kv.key: kv.value for kv in s.values})

        rospy.Subscriber("/robot/rfid/detections", RfidDetection, on_det, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=20)
        fault = rospy.Publisher("/emulator/fault", String, queue_size=10)
        rospy.wait_for_service("/robot/rfid/read", timeout=20)
        read = rospy.ServiceProxy("/robot/rfid/read", ReadTag)
        write = rospy.ServiceProxy("/robot/rfid/write", WriteTag)
        deadline = time.time() + 15
        while time.time() < deadline:
            with lock:
                uids = {u for _, u, _ in seen}
            if uids >= {A, B}:
                break
            time.sleep(0.2)
        self.assertEqual(uids, {A, B})
        with lock:
            self.assertEqual(seen[-1][2], "robot")
        data = [(i * 37 + 11) % 256 for i in range(256)]
        w = write(uid=A, offset=0, data=data)
        self.assertTrue(w.success, w.message)
        self.assertEqual(w.written, 256)
        r = read(uid=A, offset=0, length=0)
        self.assertTrue(r.success, r.message)
        self.assertEqual(list(bytearray(r.memory.data)), data)
        r = read(uid=A, offset=64, length=10)
        self.assertEqual(list(bytearray(r.memory.data)), data[64:74])
        r = read(uid=B, offset=0, length=16)
        self.assertEqual(list(bytearray(r.memory.data)), [0] * 16, "the other tag is untouched")
        r = read(uid="E0070000DEADBEEF", offset=0, length=4)
        self.assertFalse(r.success)
        self.assertIn("no tag", r.message)
        # Faults: every read during them is right or refused, never wrong.
        wrong = ok = refused = 0
        for f, seconds in (("corrupt 6", 2.0), ("garbage 6", 2.0), ("silence 1.5", 4.0), ("unplug 1.5", 5.0)):
            fault.publish(String(data=f))
            end = time.time() + seconds
            while time.time() < end:
                try:
                    r = read(uid=A, offset=0, length=0)
                except rospy.ServiceException:
                    r = None
                if r is None or not r.success:
                    refused += 1
                elif list(bytearray(r.memory.data)) == data:
                    ok += 1
                else:
                    wrong += 1
                time.sleep(0.1)
        self.assertEqual(wrong, 0, "a read returned wrong bytes")
        self.assertGreater(ok, 20)
        self.assertGreater(refused, 0, "silence and unplugging must show as failed requests")
        t_end = time.time()
        time.sleep(2.0)
        with lock:
            late = [u for t, u, _ in seen if t > t_end]
            d = dict(diag)
        self.assertIn(A, late, "no detections after the faults")
        self.assertGreater(int(d.get("replies dropped: bad CRC", 0)) + int(d.get("commands retried", 0)), 3, d)
        self.assertGreaterEqual(int(d.get("connections lost", 0)), 1, d)


if __name__ == "__main__":
    rospy.init_node("rfid_emulated_test")
    rostest.rosrun("rescue_drivers", "rfid_emulated", RfidEmulated)
