"""The bring-up check's evaluation on hand-made observations: each kind of fault is reported as what it is, and a
complete bring-up passes. The requirement tables shipped in config/bringup parse."""
import glob
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
from rescue_launch import bringup  # noqa: E402

CONFIG = os.path.join(HERE, "..", "config", "bringup")
LURKER_URDF = os.path.join(HERE, "..", "..", "rescue_description", "urdf", "lurker.urdf")


def healthy(req, now=100.0, window=5.0):
    obs = bringup.Observations()
    for t, spec in req["topics"].items():
        obs.topic_types[t] = spec["type"]
        n = int(max(spec["min_rate"], 1.0) * window * 2)
        obs.arrivals[t] = [now - window + window * (k + 0.5) / n for k in range(n)]
    for f in req["sensors"]:
        obs.frames[f] = 0.0  # static
    obs.frames["__odometry__"] = now - 0.05
    obs.services = set(req["services"])
    return obs


def status(findings, name, kind=None):
    got = [f.status for f in findings
           if (f.name == name or f.name.endswith("-> " + name)) and (kind is None or f.kind == kind)]
    assert got, "no finding for %s" % name
    return got[0]


@pytest.mark.parametrize("role", ["zerg", "lurker", "responder"])
def test_a_complete_bring_up_passes(role):
    req = bringup.load_requirements(os.path.join(CONFIG, role + ".yaml"))
    findings = bringup.evaluate(req, healthy(req), 100.0, 5.0)
    assert bringup.failures(findings) == []
    assert len(findings) == len(req["sensors"]) + 1 + len(req["topics"]) + len(req["services"])


def test_every_fault_is_named():
    req = bringup.load_requirements(os.path.join(CONFIG, "zerg.yaml"))
    obs = healthy(req)
    del obs.frames["laser"]                             # robot_state_publisher not running / URDF without it
    del obs.topic_types["wheel_encoders"]               # MCU driver down
    obs.arrivals["scan"] = [96.0, 98.0]                 # 0.4 Hz
    obs.arrivals["imu/data"] = []                       # publisher there, nothing arrives
    obs.topic_types["odom"] = "geometry_msgs/PoseStamped"
    obs.services.discard("rfid/write")
    obs.frames["__odometry__"] = 90.0                   # pose tracker stopped 10 s ago
    del obs.topic_types["camera_color/image_raw"]       # optional: reported, not a failure
    f = bringup.evaluate(req, obs, 100.0, 5.0)
    assert status(f, "laser") == bringup.MISSING
    assert status(f, "wheel_encoders") == bringup.MISSING
    assert status(f, "scan") == bringup.SLOW
    assert status(f, "imu/data") == bringup.STALE
    assert status(f, "odom") == bringup.WRONG_TYPE
    assert status(f, "rfid/write") == bringup.MISSING
    assert status(f, "odom -> base_link") == bringup.STALE
    assert status(f, "camera_color/image_raw") == bringup.MISSING
    failed = {x.name for x in bringup.failures(f)}
    assert "camera_color/image_raw" not in failed
    assert failed == {"base_link -> laser", "wheel_encoders", "scan", "imu/data", "odom", "rfid/write", "odom -> base_link"}
    text = bringup.report("zerg1", f)
    assert "MISSING" in text and "SLOW" in text and "zerg1" in text


def test_a_standing_responder_is_not_stale():
    req = bringup.load_requirements(os.path.join(CONFIG, "responder.yaml"))
    obs = healthy(req)
    obs.frames["__odometry__"] = 100.0 - 120.0  # its last step two minutes ago
    obs.arrivals["imu/data"] = [99.9 - 0.01 * k for k in range(400)]  # 100 Hz, the last 0.1 s ago
    f = bringup.evaluate(req, obs, 100.0, 5.0)
    assert status(f, "odom -> base_link") == bringup.OK
    assert status(f, "imu/data") == bringup.OK  # max_age 0 is about the frame; a topic has its own margin
    del obs.frames["__odometry__"]
    assert status(bringup.evaluate(req, obs, 100.0, 5.0), "odom -> base_link") == bringup.MISSING


def test_joints_from_the_urdf_and_unknown_joint_states():
    req = bringup.load_requirements(os.path.join(CONFIG, "lurker.yaml"))
    with open(LURKER_URDF) as fh:
        joints = bringup.movable_joints(fh.read())
    assert joints[0] == {"front_flipper_joint", "rear_flipper_joint", "laser_tilt_joint"}
    obs = healthy(req)
    obs.joint_names = {"front_flipper_joint", "rear_flipper_joint", "laser_tilt", "elbow"}  # tilt misnamed, a stray
    f = bringup.evaluate(req, obs, 100.0, 5.0, joints)
    assert status(f, "laser_tilt_joint") == bringup.MISSING
    assert status(f, "elbow") == bringup.UNKNOWN
    assert status(f, "laser_tilt", "joint") == bringup.UNKNOWN
    assert status(f, "front_flipper_joint") == bringup.OK
    # A moving frame whose joint state stopped is stale.
    obs.frames["laser_tilt"] = 95.0
    assert status(bringup.evaluate(req, obs, 100.0, 5.0, joints), "laser_tilt", "frame") == bringup.STALE


def test_bad_requirement_files_say_what_is_wrong(tmp_path):
    p = tmp_path / "r.yaml"
    p.write_text("topics: {scan: {min_rate: 5}}\n")
    with pytest.raises(bringup.RequirementsError, match="topics.scan needs type"):
        bringup.load_requirements(str(p))
    p.write_text("frame: {}\n")
    with pytest.raises(bringup.RequirementsError, match="unknown key"):
        bringup.load_requirements(str(p))
    with pytest.raises(bringup.RequirementsError, match="cannot be read"):
        bringup.load_requirements(str(tmp_path / "absent.yaml"))
    with pytest.raises(bringup.RequirementsError, match="not valid XML"):
        bringup.movable_joints("<robot")


def test_the_shipped_tables_parse():
    files = glob.glob(os.path.join(CONFIG, "*.yaml"))
    assert len(files) == 4  # zerg, lurker, responder, generic
    for path in files:
        req = bringup.load_requirements(path)
        assert req["sensors"] and req["topics"]
