"""The bring-up check's ROS side: what one agent's frames, topics, services and joints look like on a running
system (master, tf2, subscriptions), evaluated by rescue_launch.bringup. Used by the bringup_check node and by
rostests."""

import os
import threading
import time

import rosgraph
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import JointState

from rescue_launch import bringup


def config_dir():
    """rescue_launch's config/bringup (rospkg finds the package in a devel or an install space)."""
    try:
        import rospkg
        return os.path.join(rospkg.RosPack().get_path("rescue_launch"), "config", "bringup")
    except Exception:  # rospkg missing or the package not on ROS_PACKAGE_PATH: beside the source
        return os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config", "bringup")


class Checker:
    """One agent's check on a running system; agent, role, requirements and window default to the node's private
    parameters (~agent, ~role, ~requirements: a table other than config/bringup/<role>.yaml, ~window)."""

    def __init__(self, agent=None, role=None, requirements=None, window=None):
        self.agent = (agent or rospy.get_param("~agent")).strip("/")
        self.role = role or rospy.get_param("~role")
        default = os.path.join(config_dir(), self.role + ".yaml")
        self.req = bringup.load_requirements(requirements or rospy.get_param("~requirements", default))
        self.window = float(window or rospy.get_param("~window", 5.0))  # s of ROS time over which rates are measured
        self.lock = threading.Lock()
        self.arrivals = {t: [] for t in self.req["topics"]}
        self.joint_names = set()
        self.subs = {}
        self.tf = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.listener = tf2_ros.TransformListener(self.tf)
        self.diag = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=2)
        self.last_status = None
        rospy.Subscriber(self.name("joint_states"), JointState, self.on_joints, queue_size=20)

    def name(self, rel):
        return "/%s/%s" % (self.agent, rel)

    def frame(self, rel):
        return "%s/%s" % (self.agent, rel)

    def on_joints(self, m):
        with self.lock:
            self.joint_names.update(m.name)

    def on_message(self, topic, _msg):
        with self.lock:
            self.arrivals[topic].append(rospy.get_time())

    def subscribe(self):
        # AnyMsg: no deserialisation, any type (the type check is the master's).
        for t in self.req["topics"]:
            if t not in self.subs:
                self.subs[t] = rospy.Subscriber(self.name(t), rospy.AnyMsg, lambda m, t=t: self.on_message(t, m), queue_size=50)

    def unsubscribe(self):
        """Between checks: no subscription, so that a standing check costs its agent nothing."""
        for sub in self.subs.values():
            sub.unregister()
        self.subs = {}
        with self.lock:
            for v in self.arrivals.values():
                v[:] = []
            self.joint_names = set()

    def observe(self):
        obs = bringup.Observations()
        master = rosgraph.Master(rospy.get_name())
        types = dict(master.getTopicTypes())
        published = {t for t, _ in master.getPublishedTopics("")}
        for t in self.req["topics"]:
            if self.name(t) in published:
                obs.topic_types[t] = types.get(self.name(t))
        for s in self.req["services"]:
            try:
                master.lookupService(self.name(s))
                obs.services.add(s)
            except rosgraph.masterapi.Error:
                pass
        base = self.frame(self.req["base"])
        for f in self.req["sensors"]:
            obs.frames[f] = self.stamp(base, self.frame(f))
        if self.req["odometry"]:
            obs.frames["__odometry__"] = self.stamp(self.frame(self.req["odometry"]), base)
        now = rospy.get_time()
        with self.lock:
            for t, v in self.arrivals.items():
                v[:] = [x for x in v if x > now - self.window]
                obs.arrivals[t] = list(v)
            obs.joint_names = set(self.joint_names)
        return obs, now

    def stamp(self, parent, child):
        try:
            t = self.tf.lookup_transform(parent, child, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None
        return t.header.stamp.to_sec()

    def urdf_joints(self):
        xml = rospy.get_param(self.name("robot_description"), None)
        if xml is None:
            return None
        try:
            return bringup.movable_joints(xml)
        except bringup.RequirementsError as e:
            rospy.logerr("bringup_check: %s: %s", self.agent, e)
            return None

    def check(self):
        obs, now = self.observe()
        findings = bringup.evaluate(self.req, obs, now, self.window, self.urdf_joints())
        failed = bringup.failures(findings)
        text = bringup.report(self.agent, findings)
        status = tuple((f.name, f.status) for f in findings)
        if status != self.last_status:
            (rospy.logwarn if failed else rospy.loginfo)("bringup_check:\n%s", text)
            self.last_status = status
        d = DiagnosticStatus(name="%s: bring-up check" % self.agent, hardware_id=self.agent)
        d.level = DiagnosticStatus.ERROR if failed else (DiagnosticStatus.WARN if any(f.status != bringup.OK for f in findings) else DiagnosticStatus.OK)
        d.message = "%d of %d missing, stale or slow" % (len(failed), len(findings)) if failed else "all %d present" % len(findings)
        d.values = [KeyValue(key="%s %s" % (f.kind, f.name), value="%s %s" % (f.status, f.detail)) for f in findings]
        arr = DiagnosticArray(status=[d])
        arr.header.stamp = rospy.Time.now()
        self.diag.publish(arr)
        return findings, failed, text

    def wait_window(self):
        # The window in ROS time (a paused simulator pauses the check), bounded in wall time; under use_sim_time it
        # starts with the first /clock.
        end_wall = time.time() + max(30.0, 6.0 * self.window)
        while not rospy.is_shutdown() and rospy.get_time() <= 0.0 and time.time() < end_wall:
            time.sleep(0.05)
        start = rospy.get_time()
        while not rospy.is_shutdown() and rospy.get_time() - start < self.window and time.time() < end_wall:
            self.subscribe()
            time.sleep(0.1)
