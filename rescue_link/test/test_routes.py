"""The routing table: substitution, the command post's expansion over its peers, and the errors a wrong file gives."""
import os

import pytest
import yaml

from rescue_link.routes import expand

CONFIG = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "config", "routes")


def load(name):
    with open(os.path.join(CONFIG, name)) as f:
        return yaml.safe_load(f)["routes"]


def test_robot_and_station_tables_mirror_each_other():
    robot = expand(load("robot.yaml"), "zerg1", ["station"])
    station = expand(load("station.yaml"), "station", ["zerg1", "zerg2"])
    out = {(r.topic, r.type) for r in robot if r.direction == "out"}
    into = {(r.topic, r.type) for r in station if r.direction == "in" and r.peer == "zerg1"}
    assert out == into, "what zerg1 sends and what the command post takes differ"
    assert {(r.topic, r.type) for r in robot if r.direction == "in"} == \
        {(r.topic, r.type) for r in station if r.direction == "out" and r.peer == "zerg1"}
    assert any(r.topic == "/zerg2/rfid/edges" and r.peer == "zerg2" for r in station)
    goal = [r for r in station if r.topic == "/zerg2/explore/goto_rfid/goal"][0]
    assert goal.direction == "out" and goal.type == "rescue_msgs/GotoRfidActionGoal", "the monitoring agent's action"

    edges = [r for r in robot if r.topic == "/zerg1/rfid/edges"][0]
    assert edges.mode == "reliable" and edges.peer == "station"
    grid = [r for r in robot if r.topic == "/zerg1/local_grid"][0]
    assert grid.mode == "latest" and grid.max_rate == 0.2 and grid.compress and not edges.compress


def test_responders_send_a_subset_of_the_robots_routes():
    robot = {r.topic for r in expand(load("robot.yaml"), "a", ["station"])}
    responder = {r.topic for r in expand(load("responder.yaml"), "a", ["station"])}
    assert responder < robot


@pytest.mark.parametrize("entry, says", [
    ({"type": "rescue_msgs/RfidEdge", "direction": "out"}, "'topic' missing"),
    ({"topic": "/a", "type": "rescue_msgs/RfidEdge", "direction": "sideways"}, "direction"),
    ({"topic": "/a", "type": "RfidEdge", "direction": "out"}, "package/Message"),
    ({"topic": "/a", "type": "rescue_msgs/RfidEdge", "direction": "out", "mode": "often"}, "mode"),
    ({"topic": "/a", "type": "rescue_msgs/RfidEdge", "direction": "out", "max_rate": -1}, "max_rate"),
    ("just a string", "not a mapping"),
])
def test_bad_routes_say_what_is_wrong(entry, says):
    with pytest.raises(ValueError, match=says):
        expand([entry], "zerg1", ["station"])


def test_a_route_declared_twice_is_refused():
    e = {"topic": "/{agent}/x", "type": "std_msgs/String", "direction": "out"}
    with pytest.raises(ValueError, match="twice"):
        expand([e, dict(e)], "zerg1", ["station"])


def test_the_simulator_tables_mirror_each_other_and_publish_under_link():
    agent = expand(load("sim_agent.yaml"), "responder1", ["station"])
    station = expand(load("sim_station.yaml"), "station", ["zerg1", "responder1"])
    out = {(r.topic, r.type) for r in agent if r.direction == "out"}
    into = {(r.topic, r.type) for r in station if r.direction == "in" and r.peer == "responder1"}
    assert out == into and all(r.local == r.topic for r in agent)
    edges = [r for r in station if r.topic == "/responder1/rfid/edges"][0]
    assert edges.local == "/link/responder1/rfid/edges", "on the demo's one master the station hears the link's copy"
    assert not any(r.direction == "out" for r in station), "nothing goes back: it would loop on one master"
