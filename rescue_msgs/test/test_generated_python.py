"""Every rescue_msgs message, service and action has a generated Python class that serialises and deserialises."""
import io
import os
import glob
import importlib

import pytest

PKG_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _names(folder, ext):
    return sorted(os.path.splitext(os.path.basename(p))[0] for p in glob.glob(os.path.join(PKG_DIR, folder, "*." + ext)))


MSGS = _names("msg", "msg")
SRVS = _names("srv", "srv")
ACTIONS = _names("action", "action")


def _round_trip(cls):
    original = cls()
    buf = io.BytesIO()
    original.serialize(buf)
    copy = cls()
    copy.deserialize(buf.getvalue())
    again = io.BytesIO()
    copy.serialize(again)
    assert buf.getvalue() == again.getvalue()
    return copy


def test_folders_are_not_empty():
    assert len(MSGS) >= 30 and len(SRVS) >= 5 and len(ACTIONS) >= 1


@pytest.mark.parametrize("name", MSGS)
def test_message_round_trip(name):
    cls = getattr(importlib.import_module("rescue_msgs.msg"), name)
    assert cls._type == "rescue_msgs/" + name
    _round_trip(cls)


@pytest.mark.parametrize("name", SRVS)
def test_service_round_trip(name):
    mod = importlib.import_module("rescue_msgs.srv")
    assert getattr(mod, name)._type == "rescue_msgs/" + name
    _round_trip(getattr(mod, name + "Request"))
    _round_trip(getattr(mod, name + "Response"))


@pytest.mark.parametrize("name", ACTIONS)
def test_action_round_trip(name):
    mod = importlib.import_module("rescue_msgs.msg")
    for suffix in ("Action", "Goal", "Result", "Feedback", "ActionGoal", "ActionResult", "ActionFeedback"):
        _round_trip(getattr(mod, name + suffix))


def test_values_survive():
    from rescue_msgs.msg import RfidEdge
    e = RfidEdge(agent="responder1", from_uid="A", to_uid="B", kind=RfidEdge.LOOP)
    e.displacement.x = 2.25
    e.covariance = [0.0] * 9
    e.covariance[8] = 0.03
    buf = io.BytesIO()
    e.serialize(buf)
    copy = RfidEdge()
    copy.deserialize(buf.getvalue())
    assert copy.agent == "responder1" and copy.displacement.x == 2.25 and copy.covariance[8] == 0.03
    assert copy.kind == RfidEdge.LOOP
