"""The generic robot's entry: its launch file refuses a robot without odometry, saying which argument is missing;
the CARMEN converter writes the standard topics of a real log and refuses a bad log or tag schedule."""
import gzip
import math
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
from rescue_launch import carmen  # noqa: E402

LAUNCH = os.path.join(HERE, "..", "generic_robot.launch")
LOG = os.path.join(HERE, "..", "..", "test", "data", "generic_robot", "mit-csail-0-75s.clf.gz")


def test_a_generic_robot_without_odometry_is_refused():
    import roslaunch.config
    from roslaunch.core import RLException
    with pytest.raises(RLException) as e:
        roslaunch.config.load_config_default([(LAUNCH, ["scan_topic:=/scan"])], None, verbose=False)
    assert "odom_topic" in str(e.value)
    cfg = roslaunch.config.load_config_default([(LAUNCH, ["odom_topic:=/odom"])], None, verbose=False)
    names = {n.name for n in cfg.nodes}
    assert {"odometry_increments", "sensor_relay", "scan_matcher", "rfid_edge_estimator"} <= names
    remaps = {n.name: dict(n.remap_args) for n in cfg.nodes}
    assert remaps["odometry_increments"]["odom_in"] == "/odom"


def test_carmen_log_to_standard_topics(tmp_path):
    flaser, t0 = carmen.read_flaser(LOG, 0.0, 10.0)
    assert 40 < len(flaser) < 60 and all(len(r) == 361 for _, r, _, _ in flaser)
    sched = tmp_path / "tags.yaml"
    sched.write_text("tags:\n  - {uid: E0070000000CA001, reads: [2.0, 8.0]}\n")
    out = str(tmp_path / "x.bag")
    summary = carmen.write_bag(flaser, t0, out, carmen.load_tags(str(sched)))
    assert summary["tag_reads"] == 2 and summary["scans"] == len(flaser)
    import rosbag
    with rosbag.Bag(out) as bag:
        topics = bag.get_type_and_topic_info().topics
        assert set(topics) == {"/scan", "/odom", "/tf", "/tf_static", "/rfid/detections"}
        _, scan, _ = next(bag.read_messages(["/scan"]))
        assert scan.header.frame_id == "laser" and len(scan.ranges) == 361
        assert abs(scan.angle_increment - math.pi / 360) < 1e-9
        # 81.91 m, CARMEN's "no return", becomes +inf (REP 117), not a wall at 82 m.
        assert any(math.isinf(r) for _, m, _ in bag.read_messages(["/scan"]) for r in m.ranges)
        reads = [m for _, m, _ in bag.read_messages(["/rfid/detections"])]
        assert [round(m.header.stamp.to_sec() - t0) for m in reads] == [2, 8]


def test_bad_logs_and_schedules(tmp_path):
    with pytest.raises(carmen.CarmenError, match="cannot be read"):
        carmen.read_flaser(str(tmp_path / "absent.clf"))
    bad = tmp_path / "bad.clf"
    bad.write_text("FLASER 3 1.0 2.0\n")
    with pytest.raises(carmen.CarmenError, match="bad.clf:1"):
        carmen.read_flaser(str(bad))
    with gzip.open(str(tmp_path / "empty.clf.gz"), "wt") as f:
        f.write("# no scans\nODOM 0 0 0 0 0 0 1.0 host 1.0\n")
    with pytest.raises(carmen.CarmenError, match="no FLASER line"):
        carmen.read_flaser(str(tmp_path / "empty.clf.gz"))
    sched = tmp_path / "tags.yaml"
    sched.write_text("tags: [{uid: e007, reads: [1]}]\n")
    with pytest.raises(carmen.CarmenError, match="16 upper-case hex digits"):
        carmen.load_tags(str(sched))
