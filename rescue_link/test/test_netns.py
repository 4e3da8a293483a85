"""The team link between separate hosts: a robot in its own Linux network namespace (its own ROS master, bridge and
edge source) joined to the command post (broker, bridge, RFID-SLAM station) by a veth pair, with real faults: the
link taken down for 8 s, the robot's bridge killed -9 and restarted, the broker killed -9 and restarted. Runs
bench/radio_faults --quick and checks what it found: every edge produced is in the station's graph once.

Needs root and network namespaces (`ip netns`); where the machine has neither, the test is skipped and says why."""
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
BENCH = os.path.join(ROOT, "bench", "radio_faults")


def namespaces_unavailable():
    if os.geteuid() != 0:
        return "network namespaces need root (run make test as root to include this test)"
    probe = subprocess.run(["ip", "netns", "add", "rl_probe"], capture_output=True, text=True)
    if probe.returncode != 0:
        return "this machine cannot create network namespaces: %s" % (probe.stderr.strip() or probe.returncode)
    subprocess.run(["ip", "netns", "del", "rl_probe"], capture_output=True)
    return None


def test_nothing_lost_or_applied_twice_across_namespaces():
    why = namespaces_unavailable()
    if why:
        pytest.skip(why)
    env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", ""))
    r = subprocess.run([sys.executable, BENCH, "--quick"], capture_output=True, text=True, timeout=240, env=env)
    lines = [x for x in r.stdout.splitlines() if x.startswith("{")]
    assert lines, "radio_faults printed no result (exit %d):\n%s\n%s" % (r.returncode, r.stdout[-2000:], r.stderr[-2000:])
    out = json.loads(lines[-1])
    assert out["produced"] >= 100, out  # 30 s at 5 edges/s
    assert out["lost"] == 0, "edges missing from the station's graph: %s (logs in %s)" % (out, out["logs"])
    assert out["duplicated_effects"] == 0, out
    assert out["delivered"] == out["produced"]
    assert all(v is not None for v in out["catch_up_s"].values()), "a fault after which the station never caught up"
    assert r.returncode == 0
