"""Bring-up check of one agent: which frames, topics, services and joints its nodes need, and which are missing,
stale, too slow, of the wrong type or unknown. ROS-free: the bringup_check node feeds it what it observed.

A requirements table (config/bringup/<role>.yaml) names (max_age 0: a moving frame is never stale), relative to the agent's namespace, the sensor frames under
base_link, the odometry frame, topics with their type and least rate, and services. The robot's URDF adds its
movable joints, which joint_states must carry; a joint_states entry the URDF lacks is reported too.
"""

from collections import namedtuple

import yaml
from lxml import etree

OK, MISSING, STALE, SLOW, WRONG_TYPE, UNKNOWN = "ok", "missing", "stale", "slow", "wrong type", "unknown"
Finding = namedtuple("Finding", "kind name status detail")


class RequirementsError(Exception):
    pass


def load_requirements(path):
    try:
        with open(path) as f:
            doc = yaml.safe_load(f) or {}
    except OSError as e:
        raise RequirementsError("requirements %s cannot be read: %s" % (path, e.strerror))
    except yaml.YAMLError as e:
        raise RequirementsError("requirements %s do not parse: %s" % (path, e))
    unknown = set(doc) - {"frames", "topics", "services"}
    if unknown:
        raise RequirementsError("requirements %s: unknown key(s) %s" % (path, ", ".join(sorted(unknown))))
    frames = doc.get("frames") or {}
    req = {"base": frames.get("base", "base_link"), "sensors": list(frames.get("sensors") or []),
           "odometry": frames.get("odometry", ""), "max_age": float(frames.get("max_age", 1.0)),
           "topics": {}, "services": list(doc.get("services") or [])}
    for name, t in (doc.get("topics") or {}).items():
        if not isinstance(t, dict) or "type" not in t:
            raise RequirementsError("requirements %s: topics.%s needs type:" % (path, name))
        req["topics"][name] = {"type": t["type"], "min_rate": float(t.get("min_rate", 0.0)),
                               "optional": bool(t.get("optional", False))}
    return req


def movable_joints(urdf_xml):
    """The names of a URDF's joints that move (not fixed), and of all its joints."""
    try:
        robot = etree.fromstring(urdf_xml.encode("utf-8") if isinstance(urdf_xml, str) else urdf_xml)
    except etree.XMLSyntaxError as e:
        raise RequirementsError("robot_description is not valid XML: %s" % e)
    joints = robot.findall("joint")
    return ({j.get("name") for j in joints if j.get("type") not in ("fixed", None)}, {j.get("name") for j in joints})


class Observations:
    """What the node saw: per topic its publishers' type and its message receipt times (s), frames' transforms,
    services, and the joint names on joint_states."""

    def __init__(self):
        self.topic_types = {}      # topic -> type its publishers advertise (absent: no publisher)
        self.arrivals = {}         # topic -> [receipt time, ...] within the window
        self.frames = {}           # frame -> None (no transform) or the transform's stamp (0: static)
        self.services = set()      # services that exist
        self.joint_names = set()   # names seen on joint_states


def rate(times, window):
    """Messages per second over the window (the arrivals within it)."""
    return len(times) / window if window > 0 else 0.0


def evaluate(req, obs, now, window, urdf_joints=None):
    """Findings for every requirement. now: the clock of obs' times (s); window: s of observation."""
    out = []
    for f in req["sensors"]:
        stamp = obs.frames.get(f)
        if stamp is None:
            out.append(Finding("frame", "%s -> %s" % (req["base"], f), MISSING, "no transform (robot_state_publisher?)"))
        elif stamp > 0 and req["max_age"] > 0 and now - stamp > req["max_age"]:
            out.append(Finding("frame", "%s -> %s" % (req["base"], f), STALE, "last %.1f s ago (joint_states?)" % (now - stamp)))
        else:
            out.append(Finding("frame", "%s -> %s" % (req["base"], f), OK, "static" if stamp == 0 else "moving"))
    if req["odometry"]:
        stamp = obs.frames.get("__odometry__")
        name = "%s -> %s" % (req["odometry"], req["base"])
        if stamp is None:
            out.append(Finding("frame", name, MISSING, "no pose tracker publishes it"))
        elif stamp > 0 and req["max_age"] > 0 and now - stamp > req["max_age"]:
            out.append(Finding("frame", name, STALE, "last %.1f s ago" % (now - stamp)))
        else:
            out.append(Finding("frame", name, OK, ""))
    for topic, t in req["topics"].items():
        kind = "topic" if not t["optional"] else "topic (optional)"
        have = obs.topic_types.get(topic)
        if have is None:
            out.append(Finding(kind, topic, MISSING, "no publisher"))
            continue
        if have != t["type"]:
            out.append(Finding(kind, topic, WRONG_TYPE, "%s, needs %s" % (have, t["type"])))
            continue
        times = obs.arrivals.get(topic, [])
        r = rate(times, window)
        if t["min_rate"] <= 0:
            out.append(Finding(kind, topic, OK, "published (%d in %.0f s)" % (len(times), window)))
        elif not times:
            out.append(Finding(kind, topic, STALE, "a publisher, but nothing in %.0f s" % window))
        elif r < t["min_rate"]:
            out.append(Finding(kind, topic, SLOW, "%.1f Hz, needs %.1f" % (r, t["min_rate"])))
        elif now - max(times) > max(req["max_age"], 3.0 / t["min_rate"], 1.0):  # s: three periods, at least 1 s
            out.append(Finding(kind, topic, STALE, "last %.1f s ago" % (now - max(times))))
        else:
            out.append(Finding(kind, topic, OK, "%.1f Hz" % r))
    for s in req["services"]:
        out.append(Finding("service", s, OK if s in obs.services else MISSING, "" if s in obs.services else "not advertised"))
    if urdf_joints is not None:
        movable, every = urdf_joints
        for j in sorted(movable):
            out.append(Finding("joint", j, OK if j in obs.joint_names else MISSING,
                               "" if j in obs.joint_names else "not on joint_states (its links have no transform)"))
        for j in sorted(obs.joint_names - every):
            out.append(Finding("joint", j, UNKNOWN, "on joint_states but not in the robot's URDF"))
    return out


def failures(findings):
    """Findings that stop the agent from running (optional topics only warn)."""
    return [f for f in findings if f.status != OK and not f.kind.endswith("(optional)")]


def report(agent, findings):
    width = max([len(f.name) for f in findings] + [4])
    lines = ["bring-up check of %s: %d of %d ok" % (agent, sum(f.status == OK for f in findings), len(findings))]
    for f in findings:
        lines.append("  %-16s %-*s  %-10s %s" % (f.kind, width, f.name, f.status.upper() if f.status != OK else "ok", f.detail))
    return "\n".join(lines)
