#!/usr/bin/env python3
"""map_annotations.test: the station's annotation store and a robot's costmap. Asserted:
- EditMap ADD of a blocked rectangle in the map is stored (id returned, in the latched list and the YAML file, drawn
  as a closed line) and makes the robot's local_costmap lethal exactly where the map puts it in the robot's odom
  frame (odom = map turned by -90 degrees about (5, 0)), not at the mirrored place;
- a polygon of two points and one in another frame are refused with the reason; REMOVE takes the mark away from the
  costmap again; an unknown id is refused.
"""
import math
import sys
import time
import unittest

import rospy
import rostest
import yaml
from geometry_msgs.msg import Point32
from nav_msgs.msg import OccupancyGrid
from rescue_msgs.msg import MapAnnotation, MapAnnotationArray
from rescue_msgs.srv import EditMap, EditMapRequest
from sensor_msgs.msg import LaserScan
from visualization_msgs.msg import MarkerArray


def rect(x0, y0, x1, y1, kind=MapAnnotation.BLOCKED, frame="map"):
    a = MapAnnotation(type=kind, label="collapsed corridor", author="test")
    a.header.frame_id = frame
    a.polygon.points = [Point32(x=x0, y=y0), Point32(x=x1, y=y0), Point32(x=x1, y=y1), Point32(x=x0, y=y1)]
    return a


class MapAnnotations(unittest.TestCase):
    def setUp(self):
        self.costmap = None
        self.list = None
        self.markers = None
        rospy.Subscriber("/robot1/local_costmap", OccupancyGrid, self.on_cost, queue_size=2)
        rospy.Subscriber("/station/map_annotations", MapAnnotationArray, self.on_list, queue_size=2)
        rospy.Subscriber("/station/map_annotations/markers", MarkerArray, self.on_markers, queue_size=2)
        self.scan = rospy.Publisher("/robot1/scan", LaserScan, queue_size=5)

    def on_cost(self, m):
        self.costmap = m

    def on_list(self, m):
        self.list = m

    def on_markers(self, m):
        self.markers = m

    def cell(self, x, y):
        """The costmap's value at odom (x, y)."""
        g = self.costmap
        i = int(math.floor((x - g.info.origin.position.x) / g.info.resolution))
        j = int(math.floor((y - g.info.origin.position.y) / g.info.resolution))
        return g.data[j * g.info.width + i]

    def wait(self, cond, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end and not rospy.is_shutdown():
            s = LaserScan(angle_min=-math.pi, angle_increment=math.pi / 180, range_min=0.02, range_max=5.6)
            s.header.frame_id = "robot1/laser"
            s.header.stamp = rospy.Time.now()
            s.ranges = [1.5] * 360
            self.scan.publish(s)
            if cond():
                return True
            time.sleep(0.1)
        return cond()

    def test_annotations_reach_the_costmap(self):
        rospy.wait_for_service("/station/edit_map", 20.0)
        edit = rospy.ServiceProxy("/station/edit_map", EditMap)
        self.assertTrue(edit(EditMapRequest(action=EditMapRequest.CLEAR)).success)
        self.assertTrue(self.wait(lambda: self.costmap is not None, 20.0), "no local_costmap")
        # Map (4.6, 0.8) is odom (0.8, 0.4); the mirrored odom (-0.8, -0.4) stays unmarked.
        r = edit(EditMapRequest(action=EditMapRequest.ADD, annotation=rect(4.4, 0.6, 4.8, 1.0)))
        self.assertTrue(r.success, r.message)
        self.assertGreater(r.id, 0)
        self.assertTrue(self.wait(lambda: self.cell(0.8, 0.4) == 100, 10.0), "the blocked area is not lethal")
        self.assertNotEqual(self.cell(-0.8, -0.4), 100)
        self.assertNotEqual(self.cell(0.8, -0.4), 100)
        self.assertEqual(self.cell(0.95, 0.25), 100)  # map (4.75, 0.95): inside, near its corner
        self.assertNotEqual(self.cell(1.1, 0.4), 100)  # map (4.6, 1.1): 0.1 m outside
        self.assertTrue(self.wait(lambda: self.list and [a.id for a in self.list.annotations] == [r.id], 5.0))
        self.assertTrue(self.wait(lambda: self.markers and any(len(m.points) == 5 for m in self.markers.markers), 5.0))
        with open(rospy.get_param("~file")) as f:
            saved = yaml.safe_load(f)
        self.assertEqual([(a["id"], a["type"], a["label"]) for a in saved["annotations"]],
                         [(r.id, "blocked", "collapsed corridor")])
        # Refused, with the reason.
        two = rect(0, 0, 1, 1)
        two.polygon.points = two.polygon.points[:2]
        bad = edit(EditMapRequest(action=EditMapRequest.ADD, annotation=two))
        self.assertFalse(bad.success)
        self.assertIn("3 points", bad.message)
        other = edit(EditMapRequest(action=EditMapRequest.ADD, annotation=rect(0, 0, 1, 1, frame="robot1/odom")))
        self.assertFalse(other.success)
        self.assertIn("kept in map", other.message)
        # Removed: the costmap is the sensors' again.
        gone = edit(EditMapRequest(action=EditMapRequest.REMOVE, annotation=MapAnnotation(id=r.id)))
        self.assertTrue(gone.success, gone.message)
        self.assertTrue(self.wait(lambda: self.cell(0.8, 0.4) != 100, 10.0), "the removed area is still lethal")
        self.assertFalse(edit(EditMapRequest(action=EditMapRequest.REMOVE, annotation=MapAnnotation(id=999))).success)


if __name__ == "__main__":
    rospy.init_node("map_annotations_test")
    rostest.rosrun("rescue_mapping", "map_annotations", MapAnnotations, sys.argv)
