#!/usr/bin/env python3
"""The operator's commands on an exploring Zerg (explore_sim.test, which rostest launches afresh for each test), as
IncidentCommander and RoboGui send them. Asserted:
- STOP (rescue_msgs/HighLevelCommand on /zerg1/high_level_command): the robot stands still (< 5 cm in 3 s);
- commands on /zerg1/cmd_vel from another node (RoboGui driving) take precedence: the robot turns with them and the
  explorer publishes nothing on the drive topic meanwhile;
- GOTO_POSE to a point it has driven through (given in zerg1/odom): it gets there (within the goal tolerance + 0.3 m);
- an unknown behaviour is refused and counted in diagnostics; BEHAVIOR "explore": it explores again (a FRONTIER target).
"""
import math
import sys
import time
import unittest

import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from rescue_msgs.msg import ExplorationTarget, HighLevelCommand


class ExploreOperator(unittest.TestCase):
    def setUp(self):
        self.targets, self.cmds, self.diag = [], [], {}
        rospy.Subscriber("/zerg1/explore/target", ExplorationTarget,
                         lambda m: self.targets.append((rospy.Time.now().to_sec(), m.type)), queue_size=20)
        rospy.Subscriber("/zerg1/cmd_vel", Twist,
                         lambda m: self.cmds.append((time.monotonic(), m._connection_header["callerid"])), queue_size=50)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=20)
        self.cmd = rospy.Publisher("/zerg1/high_level_command", HighLevelCommand, queue_size=5)
        self.drive = rospy.Publisher("/zerg1/cmd_vel", Twist, queue_size=5)
        self.tf = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.tf)
        end = time.monotonic() + 60.0
        while rospy.Time.now().is_zero() and time.monotonic() < end:
            time.sleep(0.1)

    def on_diag(self, m):
        for s in m.status:
            if s.name.endswith("local explorer") and "zerg1" in s.hardware_id:
                self.diag = {kv.key: kv.value for kv in s.values}

    def pose(self):
        t = self.tf.lookup_transform("zerg1/odom", "zerg1/base_link", rospy.Time(0), rospy.Duration(5.0))
        q = t.transform.rotation
        return t.transform.translation.x, t.transform.translation.y, math.atan2(2 * (q.w * q.z + q.x * q.y),
                                                                                1 - 2 * (q.y * q.y + q.z * q.z))

    def wait(self, cond, timeout):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while not rospy.is_shutdown() and rospy.Time.now() < end and not cond():
            rospy.sleep(0.2)
        return cond()

    def send(self, kind, behavior="", x=0.0, y=0.0, frame="zerg1/odom"):
        c = HighLevelCommand(robot="zerg1", type=kind, behavior=behavior)
        c.header.stamp = rospy.Time.now()
        c.target.header.frame_id = frame
        c.target.pose.position.x, c.target.pose.position.y = x, y
        c.target.pose.orientation.w = 1.0
        self.cmd.publish(c)

    def test_operator_commands(self):
        tolerance = rospy.get_param("~goal_tolerance", 0.5)
        end = time.monotonic() + 10.0
        while self.cmd.get_num_connections() == 0 and time.monotonic() < end:
            time.sleep(0.1)
        trail = []
        for _ in range(25):  # where it drives while exploring: free space to send it back to
            trail.append(self.pose())
            rospy.sleep(0.4)

        # STOP: it stands still.
        self.send(HighLevelCommand.STOP)
        rospy.sleep(1.0)
        x0, y0, _ = self.pose()
        rospy.sleep(3.0)
        x1, y1, _ = self.pose()
        self.assertLess(math.hypot(x1 - x0, y1 - y0), 0.05, "moved while stopped")
        self.assertTrue(self.wait(lambda: self.diag.get("operator") == "stopped", 5.0), self.diag)

        # The operator drives: it turns, and the explorer keeps off the drive topic.
        me = rospy.get_name()
        _, _, yaw0 = self.pose()
        start = time.monotonic()
        turn = Twist()
        turn.angular.z = 0.5
        for _ in range(30):
            self.drive.publish(turn)
            time.sleep(0.1)
        stop_at = time.monotonic()
        self.drive.publish(Twist())
        _, _, yaw1 = self.pose()
        self.assertGreater(abs(math.atan2(math.sin(yaw1 - yaw0), math.cos(yaw1 - yaw0))), 0.2, "did not turn")
        theirs = [c for c in self.cmds if start + 0.3 < c[0] < stop_at and c[1] != me]
        self.assertEqual(theirs, [], "the explorer drove over the operator")

        # Back to a point it drove through.
        x, y, _ = self.pose()
        far = [p for p in trail if 1.0 <= math.hypot(p[0] - x, p[1] - y) <= 4.0]
        self.assertTrue(far, "no point of the trail 1-4 m away")
        gx, gy, _ = far[0]
        self.send(HighLevelCommand.GOTO_POSE, x=gx, y=gy)

        def there():
            px, py, _ = self.pose()
            return math.hypot(gx - px, gy - py) < tolerance + 0.3
        self.assertTrue(self.wait(there, 60.0), "did not reach the operator's target (%.2f, %.2f)" % (gx, gy))

        # An unknown behaviour is refused, then exploration again.
        refused = int(self.diag.get("operator commands refused", "0"))
        self.send(HighLevelCommand.BEHAVIOR, behavior="climb_stairs")
        self.assertTrue(self.wait(lambda: int(self.diag.get("operator commands refused", "0")) > refused, 5.0), self.diag)
        self.send(HighLevelCommand.BEHAVIOR, behavior="explore")
        at = rospy.Time.now().to_sec()
        self.assertTrue(self.wait(lambda: any(t > at + 0.5 and k == ExplorationTarget.FRONTIER for t, k in self.targets),
                                  20.0), "not exploring again")


if __name__ == "__main__":
    rospy.init_node("explore_operator_test")
    rostest.rosrun("rescue_test", "explore_operator", ExploreOperator, sys.argv)
