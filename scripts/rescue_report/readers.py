"""What a demo run left behind: the bag, the scenario, the parameters the stack ran with (params.yaml, dumped by
scripts/demo.sh while the run was up) and the drivers' last diagnostics."""
import math
from dataclasses import dataclass, field

import numpy as np
import yaml


def yaw_of(q):
    """Heading of a geometry_msgs/Quaternion (rad): its rotation about z (tf2's getYaw convention)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


@dataclass
class Run:
    """The recorded run. Trajectories are lists of tuples by time; positions in m, headings in rad."""
    truth: dict = field(default_factory=dict)        # agent -> [(t, x, y, yaw)] in the map frame
    odom: dict = field(default_factory=dict)         # estimate name -> [(t, x, y, yaw, var_x, var_y, var_yaw)] in <agent>/odom
    drops: list = field(default_factory=list)        # [(t, agent, uid, x, y)] tags dropped (true positions)
    radio: list = field(default_factory=list)        # [(t, [(a, b, connected)])]
    detections: dict = field(default_factory=dict)   # agent -> {uid} tags read
    starts: dict = field(default_factory=dict)       # agent -> (x, y, yaw) of <agent>/odom in the map
    corrected: dict = field(default_factory=dict)    # agent -> the station's last corrected path [(t, x, y, yaw)]
    loop_closed: dict = field(default_factory=dict)  # robot -> the global grid's last loop-closed keyframe path [(t, x, y, yaw)]
    heights: dict = field(default_factory=dict)      # agent -> ([(t, true z)], [(t, estimated z)])
    tilts: dict = field(default_factory=dict)        # agent -> pitch of its tilted laser (rad, down positive)
    scans: dict = field(default_factory=dict)        # robot -> every SCAN_EVERY-th planar scan: (t, angle_min, increment, range_max, ranges)
    laser_mounts: dict = field(default_factory=dict)  # robot -> (x, y, yaw) of <robot>/laser in its base frame
    monitor_cmds: list = field(default_factory=list)  # (t, robot, type, uid): the monitoring agent's orders
    monitor_conflicts: int = 0                        # conflicts left in the plans it issued (its last count)
    victims: list = field(default_factory=list)       # the victim registry's last list (dicts, see read_victims)
    annotations: list = field(default_factory=list)   # operators' map annotations: dicts id, type, label, t, polygon


WHEEL_ONLY = " (wheel odometry alone)"  # suffix of the Zergs' baseline estimate (<agent>/wheel_odom)


SCAN_EVERY = 5  # planar scans kept for the map-quality measure (which true walls the lasers hit)
MISC_TOPICS = ("/sim/tag_drops", "/sim/radio", "/tf_static", "/station/monitor_cmd", "/station/monitor/plan",
               "/station/victims", "/station/map_annotations")


def image_array(img):
    """A sensor_msgs/Image (bgr8, rgb8 or mono8) as a numpy array (BGR or grey); None if empty or another encoding."""
    if not img.data or img.encoding not in ("bgr8", "rgb8", "mono8", "8UC1"):
        return None
    ch = 1 if img.encoding in ("mono8", "8UC1") else 3
    a = np.frombuffer(bytes(img.data), np.uint8).reshape(img.height, img.step)[:, :img.width * ch]
    a = a.reshape(img.height, img.width, ch) if ch == 3 else a.reshape(img.height, img.width)
    return a[:, :, ::-1] if img.encoding == "rgb8" else a


def read_victims(m):
    """The registry's rescue_msgs/VictimList as dicts: id, agents, first_seen (s), position and corrected (map, m),
    confidence, state, detections, tag, color and thermal crops (numpy or None)."""
    return [dict(id=v.id, agents=list(v.agents), first_seen=v.header.stamp.to_sec(),
                 position=(v.position.point.x, v.position.point.y), corrected=(v.corrected.point.x, v.corrected.point.y),
                 confidence=v.confidence, state=v.state, detections=v.detections, tag=v.tag_uid,
                 color=image_array(v.color), thermal=image_array(v.thermal)) for v in m.victims]


def read_bag(path):
    import rosbag  # Debian's python3-rosbag; imported here so that the other parts need no ROS
    run = Run()
    with rosbag.Bag(path) as bag:
        topics = bag.get_type_and_topic_info().topics
        # /link/...: the team link's copies of the agents' topics at the command post (the demo's one master).
        wanted = [t for t in topics if not t.startswith("/link/") and
                  t.endswith(("/ground_truth", "/odom", "/wheel_odom", "/rfid/detections", "/pose3d")) or
                  (t.startswith("/station/") and t.endswith(("/corrected_path", "/loop_closed_path"))) or
                  t in MISC_TOPICS or (t.endswith("/scan") and t.count("/") == 2 and not t.startswith("/link/"))]
        scan_count = {}
        for topic, m, _ in bag.read_messages(topics=wanted):
            if topic.endswith("/ground_truth"):
                a = topic.split("/")[2]
                p = m.pose.pose.position
                t = m.header.stamp.to_sec()
                run.truth.setdefault(a, []).append((t, p.x, p.y, yaw_of(m.pose.pose.orientation)))
                run.heights.setdefault(a, ([], []))[0].append((t, p.z))
            elif topic.endswith("/pose3d"):
                run.heights.setdefault(topic.split("/")[1], ([], []))[1].append((m.header.stamp.to_sec(), m.pose.pose.position.z))
            elif topic.endswith("/odom") or topic.endswith("/wheel_odom"):
                a = topic.split("/")[1] + (WHEEL_ONLY if topic.endswith("/wheel_odom") else "")
                p, c = m.pose.pose.position, m.pose.covariance
                run.odom.setdefault(a, []).append((m.header.stamp.to_sec(), p.x, p.y, yaw_of(m.pose.pose.orientation), c[0], c[7], c[35]))
            elif topic.endswith("/corrected_path") or topic.endswith("/loop_closed_path"):
                poses = [(p.header.stamp.to_sec(), p.pose.position.x, p.pose.position.y, yaw_of(p.pose.orientation))
                         for p in m.poses]
                (run.corrected if topic.endswith("/corrected_path") else run.loop_closed)[topic.split("/")[2]] = poses
            elif topic.endswith("/scan"):
                r = topic.split("/")[1]
                scan_count[r] = scan_count.get(r, 0) + 1
                if scan_count[r] % SCAN_EVERY == 1:
                    run.scans.setdefault(r, []).append((m.header.stamp.to_sec(), m.angle_min, m.angle_increment,
                                                        m.range_max, np.asarray(m.ranges, dtype=np.float32)))
            elif topic == "/sim/tag_drops":
                run.drops.append((m.header.stamp.to_sec(), m.agent, m.uid, m.pose.pose.position.x, m.pose.pose.position.y))
            elif topic == "/sim/radio":
                run.radio.append((m.header.stamp.to_sec(), [(k.a, k.b, k.connected) for k in m.links]))
            elif topic == "/station/monitor_cmd":
                run.monitor_cmds.append((m.header.stamp.to_sec(), m.robot, m.type, m.target_uid))
            elif topic == "/station/victims":
                run.victims = read_victims(m)  # the last list holds every victim
            elif topic == "/station/map_annotations":  # the last list holds every annotation left
                run.annotations = [dict(id=a.id, type=("blocked", "free", "hazard")[a.type] if a.type < 3 else "?",
                                        label=a.label, t=a.header.stamp.to_sec(),
                                        polygon=[(p.x, p.y) for p in a.polygon.points]) for a in m.annotations]
            elif topic == "/station/monitor/plan":
                run.monitor_conflicts = max(run.monitor_conflicts, m.conflicts)
            elif topic.endswith("/rfid/detections"):
                run.detections.setdefault(m.agent, set()).add(m.uid)
            elif topic == "/tf_static":
                for t in m.transforms:
                    if t.child_frame_id.endswith("/laser"):
                        run.laser_mounts[t.child_frame_id.split("/")[0]] = (
                            t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation))
                    if t.child_frame_id.endswith("/laser_tilt"):
                        q = t.transform.rotation
                        run.tilts[t.child_frame_id.split("/")[0]] = math.asin(max(-1.0, min(1.0, 2.0 * (q.w * q.y - q.z * q.x))))
                    if t.header.frame_id == "map" and t.child_frame_id.endswith("/odom"):
                        run.starts[t.child_frame_id[:-5]] = (t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation))
    return run


DRIVERS = ("hokuyo", "hokuyo_tilt", "xsens", "mcu", "rfid_reader")


def driver_status(path):
    """The last diagnostics of each robot's device drivers: {agent: {driver: {key: value}}}, and the agents whose
    sensors went through the device emulators (the simulator's outputs under /<agent>/device/)."""
    import rosbag
    last = {}
    with rosbag.Bag(path) as bag:
        topics = bag.get_type_and_topic_info().topics
        emulated = {t.split("/")[1] for t in topics if t.startswith("/") and "/device/" in t}
        if "/diagnostics" not in topics:
            return last, emulated
        for _, m, _ in bag.read_messages(topics=["/diagnostics"]):
            for st in m.status:
                head = st.name.split(":")[0]
                if "/" not in head or ": " not in st.name or st.name.endswith("Frequency Status"):
                    continue
                agent, node = head.split("/")[-2:]
                if node in DRIVERS:
                    last.setdefault(agent, {})[node] = dict({kv.key: kv.value for kv in st.values}, _message=st.message)
    return last, emulated


def bringup_status(path):
    """Each agent's bring-up checks (rescue_launch bringup_check: DiagnosticStatus "<agent>: bring-up check" on
    /diagnostics), in order: {agent: [(stamp, level, message, {item: status} of what was not ok), ...]}."""
    import rosbag
    out = {}
    with rosbag.Bag(path) as bag:
        if "/diagnostics" not in bag.get_type_and_topic_info().topics:
            return out
        for _, m, _ in bag.read_messages(topics=["/diagnostics"]):
            for st in m.status:
                if st.name.endswith(": bring-up check"):
                    not_ok = {kv.key: kv.value for kv in st.values if not kv.value.startswith("ok")}
                    out.setdefault(st.name[:-len(": bring-up check")], []).append(
                        (m.header.stamp.to_sec(), st.level, st.message, not_ok))
    return out


def read_scenario(path):
    with open(path) as f:
        return yaml.safe_load(f)


def scenario_starts(scenario):
    """The agents' entry poses from the scenario: (x, y, yaw) by name."""
    out = {}
    for ag in scenario.get("agents", []):
        if "start" in ag:
            st = ag["start"]
            out[ag["name"]] = (st[0], st[1], st[2] if len(st) > 2 else 0.0)
    return out


class Parameters:
    """The ROS parameters of the run (`rosparam dump` of the whole tree), looked up by their full names."""

    def __init__(self, tree=None):
        self.tree = tree or {}

    @classmethod
    def load(cls, path):
        try:
            with open(path) as f:
                return cls(yaml.safe_load(f) or {})
        except FileNotFoundError:
            return cls({})

    def get(self, name, default=None):
        node = self.tree
        for part in name.strip("/").split("/"):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return node

    def first(self, names, default=None):
        """The value of the first of `names` that was set."""
        for n in names:
            v = self.get(n)
            if v is not None:
                return v
        return default
