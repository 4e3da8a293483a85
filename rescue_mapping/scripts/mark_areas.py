#!/usr/bin/env python3
"""Marks areas on the station's map from a file, as an operator would with rviz's Edit map tool: each annotation of
the file (the annotation store's own YAML layout: {annotations: [{type: blocked|free|hazard, label, polygon:
[[x, y], ...]}]}, map frame) becomes an EditMap ADD on ~service, ~delay seconds of ROS time (a simulation's clock)
after it starts. Prints the id the store gave each, or why it refused it; exits 1 if any was refused.

  rosrun rescue_mapping mark_areas.py _file:=marks.yaml [_delay:=20] [_service:=/station/edit_map]
"""
import sys
import time

import rospy
import yaml
from geometry_msgs.msg import Point32
from rescue_msgs.msg import MapAnnotation
from rescue_msgs.srv import EditMap, EditMapRequest

TYPES = {"blocked": MapAnnotation.BLOCKED, "free": MapAnnotation.FREE, "hazard": MapAnnotation.HAZARD}


def annotations_from(path):
    with open(path) as f:
        doc = yaml.safe_load(f) or {}
    out = []
    for i, a in enumerate(doc.get("annotations", [])):
        if a.get("type") not in TYPES:
            raise ValueError("%s: annotation %d: type must be one of %s, not %r" % (path, i + 1, sorted(TYPES), a.get("type")))
        m = MapAnnotation(type=TYPES[a["type"]], label=str(a.get("label", "")), author=str(a.get("author", "operator")))
        m.header.frame_id = "map"
        m.polygon.points = [Point32(x=float(p[0]), y=float(p[1])) for p in a.get("polygon", [])]
        out.append(m)
    return out


def main():
    rospy.init_node("mark_areas")
    path = rospy.get_param("~file")
    service = rospy.get_param("~service", "/station/edit_map")
    delay = rospy.get_param("~delay", 0.0)
    try:
        marks = annotations_from(path)
    except (OSError, ValueError, yaml.YAMLError) as e:
        rospy.logerr("mark_areas: %s", e)
        return 1
    rospy.wait_for_service(service)
    while not rospy.is_shutdown() and rospy.Time.now().is_zero():  # a simulation's clock not there yet
        time.sleep(0.1)
    rospy.sleep(delay)
    edit = rospy.ServiceProxy(service, EditMap)
    refused = 0
    for m in marks:
        r = edit(EditMapRequest(action=EditMapRequest.ADD, annotation=m))
        if r.success:
            rospy.loginfo("mark_areas: %s '%s' is annotation %d", [k for k, v in TYPES.items() if v == m.type][0], m.label, r.id)
        else:
            refused += 1
            rospy.logerr("mark_areas: '%s' refused: %s", m.label, r.message)
    return 1 if refused else 0


if __name__ == "__main__":
    sys.exit(main())
