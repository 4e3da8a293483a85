"""Two ROS masters, as on a real team: a robot's (zerg1) and the command post's, each with its team_link bridge, joined
only by a Mosquitto broker. On the robot's master a node publishes 80 RFID edges (10 Hz); on the command post's this
test subscribes to them. The broker is down when the robot starts, is killed -9 in the middle, and the command post's
bridge is killed -9 and restarted: every edge must arrive, in order, repeated at most once at that kill. Then a high-level command goes the other
way, and the GotoRfid action makes a round trip (goal there, result back). Each process gets its own free ports; nothing is shared with other tests."""
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from mosquitto_broker import MOSQUITTO, Broker, free_port, wait_port  # noqa: E402  (beside this file)

PKG = os.path.dirname(HERE)
N = 80

pytestmark = pytest.mark.skipif(not os.path.exists(MOSQUITTO) or not shutil.which("rosmaster", path="/usr/bin"),
                                reason="needs mosquitto and rosmaster (make setup)")


class Host:
    """The environment of one machine of the team: its own ROS master."""

    def __init__(self, tmp, name):
        self.port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % self.port, ROS_IP="127.0.0.1",
                        ROS_HOME=os.path.join(tmp, name), PYTHONUNBUFFERED="1")
        self.env["PATH"] = "/usr/bin:" + self.env.get("PATH", "")
        os.makedirs(self.env["ROS_HOME"], exist_ok=True)
        self.log = open(os.path.join(tmp, name + ".log"), "w")
        self.procs = [self.run(["/usr/bin/rosmaster", "--core", "-p", str(self.port)])]
        assert wait_port(self.port), "rosmaster of %s did not come up" % name

    def run(self, cmd):
        p = subprocess.Popen(cmd, env=self.env, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)
        return p

    def bridge(self, agent, routes, peers, broker):
        script = os.path.join(PKG, "scripts", "team_link")
        p = self.run([sys.executable, script, "__name:=team_link", "_agent:=" + agent,
                      "_routes_file:=" + os.path.join(PKG, "config", "routes", routes),
                      "_peers:=[%s]" % ",".join(peers), "_broker_port:=%d" % broker.port, "_resend_after:=0.5",
                      "_keepalive:=1.0"])
        self.procs.append(p)
        return p

    def close(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(5)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
        self.log.close()


def publish_edges(n):
    """Run in the robot's host: n RfidEdge messages at 10 Hz, counter = 1..n."""
    import rospy
    from rescue_msgs.msg import RfidEdge
    rospy.init_node("edge_source")
    pub = rospy.Publisher("/zerg1/rfid/edges", RfidEdge, queue_size=100)
    deadline = time.time() + 20
    while pub.get_num_connections() == 0 and time.time() < deadline:
        time.sleep(0.05)
    for i in range(1, n + 1):
        pub.publish(RfidEdge(agent="zerg1", from_uid="T%d" % (i - 1), to_uid="T%d" % i, counter=i))
        time.sleep(0.1)
    time.sleep(2.0)


def test_edges_cross_between_two_masters_through_outages(tmp_path):
    tmp = str(tmp_path)
    broker = Broker(os.path.join(tmp, "broker"), persistence=False, start=False)
    robot, post = Host(tmp, "zerg1"), Host(tmp, "station")
    try:
        robot.bridge("zerg1", "robot.yaml", ["station"], broker)  # the broker is not up yet: it must cope
        post_bridge = post.bridge("station", "station.yaml", ["zerg1"], broker)
        robot.run([sys.executable, os.path.abspath(__file__), "--publish", str(N)])
        # This test's own node lives on the command post's master.
        os.environ.update(ROS_MASTER_URI=post.env["ROS_MASTER_URI"], ROS_IP="127.0.0.1")
        import rospy
        from rescue_msgs.msg import HighLevelCommand, RfidEdge
        rospy.init_node("two_masters_test", anonymous=True, disable_signals=True)
        got, lock = [], threading.Lock()
        rospy.Subscriber("/zerg1/rfid/edges", RfidEdge, lambda m: (lock.acquire(), got.append(m.counter),
                                                                   lock.release()))
        time.sleep(1.5)
        broker.start()

        def count():
            with lock:
                return len(got)

        def wait(cond, timeout):
            deadline = time.time() + timeout
            while time.time() < deadline and not cond():
                time.sleep(0.05)
            return cond()

        assert wait(lambda: count() >= 20, 30), "edges did not cross: %d" % count()
        broker.kill()
        time.sleep(1.5)
        broker.start()
        assert wait(lambda: count() >= 45, 30), "edges did not resume after the broker's restart: %d" % count()
        os.killpg(post_bridge.pid, signal.SIGKILL)
        post_bridge.wait()
        time.sleep(1.0)
        post.bridge("station", "station.yaml", ["zerg1"], broker)
        assert wait(lambda: count() >= N, 40), "%d of %d edges arrived" % (count(), N)
        time.sleep(1.5)
        with lock:
            seen = list(got)
        # Nothing lost, in order. A bridge killed -9 between publishing a message on ROS and committing that to its
        # inbox publishes it once more when it is resent (at least once at the ROS boundary, where no publication
        # can be confirmed; the station's graph drops a repeated edge by its key): at most one repeat per kill.
        assert sorted(set(seen)) == list(range(1, N + 1)), "lost: %s" % sorted(set(range(1, N + 1)) - set(seen))
        assert all(b >= a for a, b in zip(seen, seen[1:])), "out of order: %s" % seen
        assert len(seen) - N <= 1, "repeated: %s" % seen
        # And back: a command from the command post reaches the robot's master.
        pub = rospy.Publisher("/zerg1/high_level_command", HighLevelCommand, queue_size=5)
        probe = robot.run([sys.executable, os.path.abspath(__file__), "--expect-command"])
        time.sleep(2.0)
        pub.publish(HighLevelCommand(robot="zerg1", type=HighLevelCommand.BEHAVIOR, behavior="go_home"))
        assert probe.wait(20) == 0, "the command did not reach the robot's master"
        # Request and response: the monitoring agent's GotoRfid action, server on the robot, client here, through
        # the two bridges (actionlib's goal, cancel, status, feedback and result topics are routes).
        robot.run([sys.executable, os.path.abspath(__file__), "--goto-server"])
        import actionlib
        from rescue_msgs.msg import GotoRfidAction, GotoRfidGoal, GotoRfidResult
        client = actionlib.SimpleActionClient("/zerg1/explore/goto_rfid", GotoRfidAction)
        assert client.wait_for_server(rospy.Duration(30)), "the robot's action server not seen through the link"
        client.send_goal(GotoRfidGoal(uid="E007000000000042"))
        assert client.wait_for_result(rospy.Duration(30)), "no result came back through the link"
        result = client.get_result()
        assert result.status == GotoRfidResult.ACCOMPLISHED and result.reason == "reached E007000000000042"
    finally:
        robot.close()
        post.close()
        if broker.proc and broker.proc.poll() is None:
            broker.kill()


def expect_command():
    import rospy
    from rescue_msgs.msg import HighLevelCommand
    rospy.init_node("command_probe")
    m = rospy.wait_for_message("/zerg1/high_level_command", HighLevelCommand, timeout=15)
    sys.exit(0 if m.type == HighLevelCommand.BEHAVIOR and m.behavior == "go_home" else 3)


def goto_server():
    """Run in the robot's host: a GotoRfid server that reaches every tag at once."""
    import actionlib
    import rospy
    from rescue_msgs.msg import GotoRfidAction, GotoRfidResult
    rospy.init_node("goto_server")
    server = None

    def execute(goal):
        server.set_succeeded(GotoRfidResult(status=GotoRfidResult.ACCOMPLISHED, reason="reached " + goal.uid))

    server = actionlib.SimpleActionServer("/zerg1/explore/goto_rfid", GotoRfidAction, execute, auto_start=False)
    server.start()
    rospy.spin()


if __name__ == "__main__":
    if sys.argv[1] == "--goto-server":
        goto_server()
    elif sys.argv[1] == "--publish":
        publish_edges(int(sys.argv[2]))
    elif sys.argv[1] == "--expect-command":
        expect_command()
