#!/usr/bin/env python3
"""rostest node of joystick_emulated.test: nothing drives without the dead man; with it the stick gives cmd_vel and
the Lurker's track relays; releasing it sends one stop; unknown records are ignored; after the pad is unplugged the
teleop stops the robot and the driver reads the pad again when it is back, and a pad replaced under the same name."""
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from sensor_msgs.msg import Joy
from std_msgs.msg import String

from rescue_msgs.msg import LurkerCommand

DEADMAN, LIN = 4, 1


class JoystickEmulated(unittest.TestCase):
    def test_teleop(self):
        lock = threading.Lock()
        cmds, lurker, joys = [], [], []
        rospy.Subscriber("/cmd_vel", Twist, lambda m: (lock.acquire(), cmds.append((time.time(), m)), lock.release()))
        rospy.Subscriber("/lurker_cmd", LurkerCommand, lambda m: (lock.acquire(), lurker.append(m), lock.release()))
        rospy.Subscriber("/joy", Joy, lambda m: (lock.acquire(), joys.append((time.time(), m)), lock.release()))
        pad = rospy.Publisher("/emu/joy_in", Joy, queue_size=10)
        fault = rospy.Publisher("/emulator/fault", String, queue_size=10)

        def press(axes, buttons, seconds):
            end = time.time() + seconds
            while time.time() < end:
                pad.publish(Joy(axes=axes, buttons=buttons))
                time.sleep(0.05)

        deadline = time.time() + 10
        while time.time() < deadline and not joys:
            time.sleep(0.1)
        self.assertTrue(joys, "the driver published no Joy (autorepeat of the initial state)")
        axes, buttons = [0.0] * 6, [0] * 12
        axes[LIN] = 0.8
        press(axes, buttons, 1.0)
        with lock:
            self.assertEqual(cmds, [], "drove without the dead man")
        buttons[DEADMAN] = 1
        fault.publish(String(data="garbage 5"))
        press(axes, buttons, 1.0)
        with lock:
            self.assertTrue(cmds, "no cmd_vel with the dead man held")
            c = cmds[-1][1]
            tracks = lurker[-1]
        self.assertAlmostEqual(c.linear.x, 0.5 * (0.8 - 0.1) / 0.9, delta=0.01)
        self.assertEqual((tracks.left_track, tracks.right_track), (1, 1))
        buttons[DEADMAN] = 0
        press(axes, buttons, 0.5)
        with lock:
            n_after_release = len(cmds)
            self.assertEqual(cmds[-1][1].linear.x, 0.0, "release must stop the robot")
        press(axes, buttons, 0.5)
        with lock:
            self.assertEqual(len(cmds), n_after_release, "commands kept coming after the release")
        # Driving, then the pad is pulled: the driver's last message releases everything, the teleop stops.
        buttons[DEADMAN] = 1
        press(axes, buttons, 0.5)
        # The pad stays away 3 s; the stop (the driver's release message, or the teleop's 0.5 s input timeout) must
        # come while it is away (a generous window: under a loaded machine the fault itself arrives late).
        fault.publish(String(data="unplug 3.0"))
        t_unplug = time.time()
        stopped = False
        while time.time() < t_unplug + 2.8 and not stopped:
            time.sleep(0.05)
            with lock:
                stopped = any(m.linear.x == 0.0 for t, m in cmds if t > t_unplug)
        self.assertTrue(stopped, "no stop after the pad vanished")
        with lock:
            self.assertEqual([m for t, m in cmds if t > t_unplug][-1].linear.x, 0.0, "driving again while the pad is away")
        time.sleep(max(0.0, t_unplug + 4.0 - time.time()))  # back at +3 s, reopened within the 0.5 s back-off
        # Driving again within a few seconds (a loaded machine delays the reopening, not the outcome: 5 s failed once
        # in CI with the other tests running beside it).
        late = []
        until = time.time() + 12.0
        while time.time() < until and not (late and late[-1].linear.x > 0.3):
            press(axes, buttons, 0.5)
            with lock:
                late = [m for t, m in cmds if t > t_unplug + 4.0]
        self.assertTrue(late and late[-1].linear.x > 0.3, "the pad is back but nothing drives")
        # A new pad under the same name, the old one open and silent: the driver notices the name now refers to
        # another file (checked every second) and reads the new one, which starts released.
        fault.publish(String(data="replace"))
        t_replace = time.time()
        released = []
        until = time.time() + 10.0
        while time.time() < until and not released:
            time.sleep(0.1)
            with lock:
                released = [m for t, m in cmds if t > t_replace and m.linear.x == 0.0]
        self.assertTrue(released, "no stop after the pad was replaced (still reading the old one?)")
        again = []
        until = time.time() + 10.0
        while time.time() < until and not (again and again[-1].linear.x > 0.3):
            press(axes, buttons, 0.5)
            with lock:
                again = [m for t, m in cmds if t > t_replace]
        self.assertTrue(again and again[-1].linear.x > 0.3, "the replaced pad does not drive")


if __name__ == "__main__":
    rospy.init_node("joystick_emulated_test")
    rostest.rosrun("rescue_drivers", "joystick_emulated", JoystickEmulated)
