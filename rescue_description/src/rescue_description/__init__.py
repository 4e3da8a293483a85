"""A robot's description for one agent: rescue_description's nominal URDF with a calibration file's measured mounts.

ROS-free (lxml, PyYAML): `robot_description` prints the result for `<param command=...>`; the tests call
`describe` directly.
"""

import math
import os

import yaml
from lxml import etree

ROBOTS = ("zerg", "lurker", "responder")
URDF_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "urdf")


class DescriptionError(Exception):
    """A URDF or a calibration file that cannot be used, with what is wrong and where."""


def urdf_path(robot, urdf_dir=None):
    if robot not in ROBOTS:
        raise DescriptionError("unknown robot '%s' (one of %s; a robot of its own: --urdf FILE)" % (robot, ", ".join(ROBOTS)))
    return os.path.join(urdf_dir or URDF_DIR, robot + ".urdf")


def _triple(value, where):
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise DescriptionError("%s: must be a list of 3 numbers, not %r" % (where, value))
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise DescriptionError("%s: must be a list of 3 finite numbers, not %r" % (where, value))
        out.append(float(v))
    return out


def load_calibration(path):
    """The calibration file: {robot: <name, optional>, joints: {<joint>: {xyz: [m x3], rpy: [rad x3]}}}."""
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise DescriptionError("calibration file %s cannot be read: %s" % (path, e.strerror))
    except yaml.YAMLError as e:
        raise DescriptionError("calibration file %s does not parse: %s" % (path, str(e).replace("\n", " ")))
    if doc is None:
        doc = {}
    if not isinstance(doc, dict):
        raise DescriptionError("calibration file %s: must be a map (robot:, joints:)" % path)
    unknown = sorted(set(doc) - {"robot", "joints"})
    if unknown:
        raise DescriptionError("calibration file %s: unknown key(s) %s (robot:, joints:)" % (path, ", ".join(map(str, unknown))))
    joints = doc.get("joints") or {}
    if not isinstance(joints, dict):
        raise DescriptionError("calibration file %s: joints: must map joint names to {xyz:, rpy:}" % path)
    out = {}
    for name, mount in joints.items():
        where = "calibration file %s: joints.%s" % (path, name)
        if not isinstance(mount, dict) or not mount or set(mount) - {"xyz", "rpy"}:
            raise DescriptionError("%s: must be {xyz: [x, y, z], rpy: [roll, pitch, yaw]} (either or both)" % where)
        out[str(name)] = {k: _triple(v, where + "." + k) for k, v in mount.items()}
    return {"robot": doc.get("robot"), "joints": out}


def describe(urdf_file, calibration_file=None):
    """The URDF text of urdf_file with the calibration's joint origins in place of the nominal ones."""
    try:
        tree = etree.parse(urdf_file)
    except OSError:
        raise DescriptionError("URDF %s cannot be read" % urdf_file)
    except etree.XMLSyntaxError as e:
        raise DescriptionError("URDF %s is not valid XML: %s" % (urdf_file, e))
    robot = tree.getroot()
    if robot.tag != "robot":
        raise DescriptionError("URDF %s: the root element is <%s>, not <robot>" % (urdf_file, robot.tag))
    links = {link.get("name") for link in robot.findall("link")}
    if "base_link" not in links:
        raise DescriptionError("URDF %s has no link base_link (REP 105)" % urdf_file)
    if calibration_file:
        cal = load_calibration(calibration_file)
        if cal["robot"] is not None and cal["robot"] != robot.get("name"):
            raise DescriptionError("calibration file %s is for robot '%s', the URDF %s describes '%s'"
                                   % (calibration_file, cal["robot"], urdf_file, robot.get("name")))
        joints = {j.get("name"): j for j in robot.findall("joint")}
        for name, mount in cal["joints"].items():
            if name not in joints:
                raise DescriptionError("calibration file %s names joint '%s', which %s does not have (joints: %s)"
                                       % (calibration_file, name, urdf_file, ", ".join(sorted(joints))))
            origin = joints[name].find("origin")
            if origin is None:
                origin = etree.SubElement(joints[name], "origin")
            for key, value in mount.items():
                origin.set(key, " ".join(repr(v) for v in value))
        robot.insert(0, etree.Comment(" calibrated by %s: %s " % (os.path.basename(calibration_file), ", ".join(sorted(cal["joints"])))))
    return etree.tostring(tree, xml_declaration=True, encoding="utf-8").decode("utf-8")
