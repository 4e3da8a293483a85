"""The robots' URDFs parse (urdfdom's check_urdf) and carry every frame the stack's nodes and bring-up tables name;
a calibration file replaces the nominal mounts and a bad one fails with what is wrong."""
import os
import subprocess
import sys

import pytest
import yaml
from lxml import etree

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
from rescue_description import DescriptionError, describe, urdf_path  # noqa: E402

BRINGUP = os.path.join(HERE, "..", "..", "launch", "config", "bringup")
SCRIPT = os.path.join(HERE, "..", "scripts", "robot_description")


def origin(xml, joint):
    j = etree.fromstring(xml.encode()).find("joint[@name='%s']" % joint)
    o = j.find("origin")
    return [float(v) for v in o.get("xyz", "0 0 0").split()], [float(v) for v in o.get("rpy", "0 0 0").split()]


@pytest.mark.parametrize("robot", ["zerg", "lurker", "responder"])
def test_urdf_parses_and_has_every_frame_its_bringup_table_names(robot):
    path = urdf_path(robot)
    out = subprocess.run(["check_urdf", path], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "root Link: base_link" in out.stdout
    links = {link.get("name") for link in etree.parse(path).getroot().findall("link")}
    with open(os.path.join(BRINGUP, robot + ".yaml")) as f:
        sensors = yaml.safe_load(f)["frames"]["sensors"]
    assert set(sensors) <= links, set(sensors) - links


def test_the_lurker_has_its_movable_joints():
    robot = etree.parse(urdf_path("lurker")).getroot()
    kinds = {j.get("name"): j.get("type") for j in robot.findall("joint")}
    assert kinds["laser_tilt_joint"] == "revolute"
    assert kinds["front_flipper_joint"] == kinds["rear_flipper_joint"] == "continuous"
    assert sum(t != "fixed" for t in kinds.values()) == 3


def test_calibration_replaces_the_nominal_mounts(tmp_path):
    cal = tmp_path / "lurker1.yaml"
    cal.write_text("robot: lurker\njoints:\n  laser_joint: {xyz: [0.105, 0.0, 0.298], rpy: [0, 0, 0.0087]}\n"
                   "  imu_joint: {xyz: [0.01, 0.0, 0.16]}\n")
    xml = describe(urdf_path("lurker"), str(cal))
    assert origin(xml, "laser_joint") == ([0.105, 0.0, 0.298], [0.0, 0.0, 0.0087])
    assert origin(xml, "imu_joint")[0] == [0.01, 0.0, 0.16]
    assert origin(xml, "laser_tilt_joint")[0] == [0.2, 0.0, 0.45]  # not named: nominal
    nominal = describe(urdf_path("lurker"))
    assert origin(nominal, "laser_joint") == ([0.1, 0.0, 0.3], [0.0, 0.0, 0.0])
    # The shipped example is a valid calibration of the Lurker.
    describe(urdf_path("lurker"), os.path.join(HERE, "..", "config", "calibration_example.yaml"))


@pytest.mark.parametrize("text, message", [
    ("joints: {elbow_joint: {xyz: [0, 0, 0]}}\n", "names joint 'elbow_joint', which"),
    ("joints: {laser_joint: {xyz: [0, 0]}}\n", "joints.laser_joint.xyz: must be a list of 3 numbers"),
    ("joints: {laser_joint: {xyz: [0, .nan, 0]}}\n", "3 finite numbers"),
    ("joints: {laser_joint: {xyz: [0, 0, 0], pitch: 1}}\n", "must be {xyz"),
    ("joints: [laser_joint]\n", "joints: must map joint names"),
    ("robot: zerg\n", "is for robot 'zerg'"),
    ("mounts: {}\n", "unknown key(s) mounts"),
    ("joints: {laser_joint: {xyz: [0, 0, 0]\n", "does not parse"),
])
def test_a_bad_calibration_file_says_what_is_wrong(tmp_path, text, message):
    cal = tmp_path / "cal.yaml"
    cal.write_text(text)
    with pytest.raises(DescriptionError) as e:
        describe(urdf_path("lurker"), str(cal))
    assert message in str(e.value)
    # The command roslaunch runs: exit status 2 and the message, nothing on stdout.
    out = subprocess.run([sys.executable, SCRIPT, "--robot", "lurker", "--calibration", str(cal)], capture_output=True, text=True)
    assert out.returncode == 2 and out.stdout == "" and message in out.stderr


def test_bad_urdfs_and_robots(tmp_path):
    with pytest.raises(DescriptionError, match="unknown robot 'tank'"):
        urdf_path("tank")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='chassis'/></robot>")
    with pytest.raises(DescriptionError, match="no link base_link"):
        describe(str(bad))
    bad.write_text("<robot")
    with pytest.raises(DescriptionError, match="not valid XML"):
        describe(str(bad))
    with pytest.raises(DescriptionError, match="cannot be read"):
        describe(str(tmp_path / "absent.urdf"))
    with pytest.raises(DescriptionError, match="cannot be read"):
        describe(urdf_path("zerg"), str(tmp_path / "absent.yaml"))
