#!/usr/bin/env python3
"""Writes the replay bag of the dead reckoning test: an agent drives laps of a circle at 20 Hz.

Topics (stamps start at --start, seconds; play with `rosbag play --clock` for sim time):
  /<agent>/displacement  rescue_msgs/Displacement2D  noise-free increments (d, alpha), covariance left to the consumer
  /sim/<agent>/pose      geometry_msgs/PoseStamped   ground truth after each increment, frame "map"

The ground truth is computed in closed form (the vertices of the regular polygon that the (d, alpha) steps trace), not
by integrating, so a consumer that integrates the increments by eq 3.3 must land on it exactly.
"""
import argparse
import math

import rosbag
import rospy
from geometry_msgs.msg import PoseStamped

from rescue_msgs.msg import Displacement2D


def ground_truth(k, d, alpha):
    """Pose after k steps of (d, alpha) from the origin with heading 0.

    Step j moves d along heading (j - 1) alpha, so the position is the geometric sum
    d * sum_{j<k} exp(i j alpha) = d sin(k alpha / 2) / sin(alpha / 2) * exp(i (k - 1) alpha / 2).
    """
    if alpha == 0.0:
        return k * d, 0.0, 0.0
    chord = d * math.sin(k * alpha / 2.0) / math.sin(alpha / 2.0)
    x = chord * math.cos((k - 1) * alpha / 2.0)
    y = chord * math.sin((k - 1) * alpha / 2.0)
    phi = k * alpha
    return x, y, math.atan2(math.sin(phi), math.cos(phi))


def steps(laps, steps_per_lap):
    return int(laps * steps_per_lap)


def write(path, agent="zerg1", rate=20.0, speed=0.3, laps=2, steps_per_lap=400, start=1000.0):
    d = speed / rate
    alpha = 2.0 * math.pi / steps_per_lap
    with rosbag.Bag(path, "w") as bag:
        for k in range(1, steps(laps, steps_per_lap) + 1):
            t = rospy.Time.from_sec(start + k / rate)
            m = Displacement2D()
            m.header.stamp = t
            m.header.frame_id = agent + "/base_link"
            m.agent = agent
            m.d = d
            m.alpha = alpha
            bag.write("/%s/displacement" % agent, m, t)
            x, y, theta = ground_truth(k, d, alpha)
            p = PoseStamped()
            p.header.stamp = t
            p.header.frame_id = "map"
            p.pose.position.x, p.pose.position.y = x, y
            p.pose.orientation.z, p.pose.orientation.w = math.sin(theta / 2.0), math.cos(theta / 2.0)
            bag.write("/sim/%s/pose" % agent, p, t)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--output", required=True, help="bag file to write")
    ap.add_argument("--agent", default="zerg1")
    ap.add_argument("--laps", type=float, default=2.0)
    ap.add_argument("--steps-per-lap", type=int, default=400)
    a = ap.parse_args()
    write(a.output, agent=a.agent, laps=a.laps, steps_per_lap=a.steps_per_lap)


if __name__ == "__main__":
    main()
