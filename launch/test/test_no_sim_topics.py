"""No robot or command-post component reads the simulator's ground-truth-like topics (/sim/*): a robot learns who is
in reach from its team_link bridge, not from the simulator's radio model. Every launch file of the stack is loaded
as roslaunch would load it (default arguments, and the demo both with and without the radio-true link), and every
node that is not the simulator's own is checked: no private parameter, remapping or argument names a /sim/ topic.

Exempt, and why: the simulator's nodes (package rescue_sim, namespace /sim: the radio gate reads /sim/radio because it
*is* the simulated radio) and rosbag's recorder (it records the ground truth for the report; it drives nothing). The
test launch files (rescue_test/tests) are fixtures and may feed a node /sim/radio on purpose (drfid_radio.test)."""
import glob
import os
import textwrap

import pytest
import rosgraph.names
import roslaunch.config
import roslaunch.xmlloader
import rospkg

EXEMPT_PACKAGES = {"rescue_sim", "rosbag"}


def stack_launch_files():
    rp = rospkg.RosPack()
    files = []
    for pkg in ("rescue_launch", "rescue_link", "rescue_command"):
        d = rp.get_path(pkg)
        files += sorted(glob.glob(os.path.join(d, "*.launch")) + glob.glob(os.path.join(d, "launch", "*.launch")))
    return files


def load(path, argv=()):
    config = roslaunch.config.ROSLaunchConfig()
    loader = roslaunch.xmlloader.XmlLoader(resolve_anon=True)
    loader.load(path, config, argv=list(argv), verbose=False)
    return config


def sim_uses(config):
    """[(node, what)] for every non-exempt node that names a /sim/ topic."""
    bad = []
    for n in config.nodes:
        full = rosgraph.names.make_global_ns(n.namespace) + n.name
        if n.package in EXEMPT_PACKAGES or full.startswith("/sim/"):
            continue
        for key, p in config.params.items():
            if key.startswith(full + "/"):
                values = p.value if isinstance(p.value, list) else [p.value]
                for v in values:
                    if isinstance(v, str) and v.strip().startswith("/sim/"):
                        bad.append((full, "parameter %s = %s" % (key, v)))
        for src, dst in n.remap_args:
            if dst.startswith("/sim/"):
                bad.append((full, "remapping %s:=%s" % (src, dst)))
        if n.args and "/sim/" in n.args:
            bad.append((full, "arguments %s" % n.args))
    return bad


REQUIRED_ARGS = {"team_link.launch": ("agent:=zerg1",), "wearable_feed.launch": ("token:=test-token",),
                 "generic_robot.launch": ("odom_topic:=/odom",), "replay.launch": ("bag:=/tmp/run.bag",)}
CASES = [(f, REQUIRED_ARGS.get(os.path.basename(f), ())) for f in stack_launch_files()]
CASES += [(f, ("radio_link:=false",)) for f in stack_launch_files() if os.path.basename(f) == "demo.launch"]


@pytest.mark.parametrize("path,argv", CASES, ids=[os.path.basename(c[0]) + "".join(" " + a for a in c[1]) for c in CASES])
def test_no_component_reads_the_simulator(path, argv):
    config = load(path, argv)
    assert config.nodes or os.path.basename(path) in ("sim.launch",), "%s starts no node at all" % path
    assert sim_uses(config) == []


def test_the_check_finds_a_robot_reading_the_simulated_radio(tmp_path):
    # The check itself can fail: a robot's DRFID agent fed /sim/radio, as demo.launch did before the team link.
    f = tmp_path / "bad.launch"
    f.write_text(textwrap.dedent("""\
        <launch>
          <include file="$(find rescue_launch)/zerg.launch">
            <arg name="agent" value="zerg1"/><arg name="radio_links_topic" value="/sim/radio"/>
          </include>
          <node pkg="rescue_link" type="team_link" name="bridge"><remap from="links" to="/sim/radio"/></node>
        </launch>"""))
    bad = sim_uses(load(str(f)))
    assert ("/zerg1/drfid_agent", "parameter /zerg1/drfid_agent/radio_links_topic = /sim/radio") in bad
    assert any(node == "/bridge" and "remapping" in what for node, what in bad)
    assert len(stack_launch_files()) >= 10  # every launch file of the stack was found
