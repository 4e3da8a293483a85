"""The replay-bag generator's ground truth is consistent with the increments it writes."""
import math
import os
import sys
import tempfile

import rosbag

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import make_dead_reckoning_bag as gen  # noqa: E402


def integrate(increments):
    x = y = th = 0.0
    for d, a in increments:
        x += d * math.cos(th)
        y += d * math.sin(th)
        th += a
    return x, y, math.atan2(math.sin(th), math.cos(th))


def test_ground_truth_matches_integration_of_increments():
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "b.bag")
        gen.write(path, laps=0.75, steps_per_lap=80)
        with rosbag.Bag(path) as bag:
            inc = [(m.d, m.alpha) for _, m, _ in bag.read_messages(topics=["/zerg1/displacement"])]
            truth = [m for _, m, _ in bag.read_messages(topics=["/sim/zerg1/pose"])]
            assert len(inc) == len(truth) == 60
        x, y, th = integrate(inc)
        last = truth[-1].pose
        assert abs(x - last.position.x) < 1e-9 and abs(y - last.position.y) < 1e-9
        assert abs(th - 2.0 * math.atan2(last.orientation.z, last.orientation.w)) < 1e-9
        # Three quarters of a lap counter-clockwise from heading 0: heading -pi/2, and the position is the polygon
        # vertex 60 of 80, which lies on the circle of radius r = d / (2 sin(alpha / 2)) around (d/2, r cos(alpha/2)).
        d, a = inc[0]
        r = d / (2.0 * math.sin(a / 2.0))
        cx, cy = d / 2.0, r * math.cos(a / 2.0)
        assert abs(math.hypot(x - cx, y - cy) - r) < 1e-9
        assert abs(th + math.pi / 2) < 1e-9
        assert x < 0.0 and y > 0.0


def test_stamps_increase():
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "b.bag")
        gen.write(path, laps=0.1, steps_per_lap=100)
        with rosbag.Bag(path) as bag:
            stamps = [m.header.stamp.to_sec() for _, m, _ in bag.read_messages(topics=["/zerg1/displacement"])]
        assert all(b > a for a, b in zip(stamps, stamps[1:]))
