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


def _round_trip(original):
    """Serialises `original`, reads the bytes into a fresh instance and checks it serialises to the same bytes."""
    buf = io.BytesIO()
    original.serialize(buf)
    copy = type(original)()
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
    _round_trip(cls())


@pytest.mark.parametrize("name", SRVS)
def test_service_round_trip(name):
    mod = importlib.import_module("rescue_msgs.srv")
    assert getattr(mod, name)._type == "rescue_msgs/" + name
    _round_trip(getattr(mod, name + "Request")())
    _round_trip(getattr(mod, name + "Response")())


@pytest.mark.parametrize("name", ACTIONS)
def test_action_round_trip(name):
    mod = importlib.import_module("rescue_msgs.msg")
    for suffix in ("Action", "Goal", "Result", "Feedback", "ActionGoal", "ActionResult", "ActionFeedback"):
        _round_trip(getattr(mod, name + suffix)())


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


class _Filler:
    """Gives every field a value of its own: numbers within their type, strings, times, arrays of varying lengths."""
    SIGNED = {"int8", "int16", "int32", "int64", "byte"}
    UNSIGNED = {"uint8", "uint16", "uint32", "uint64", "char"}

    def __init__(self):
        self.n = 0

    def next(self):
        self.n += 1
        return self.n

    def value(self, t):
        import genpy
        if t.endswith("]"):
            base, size = t[:t.index("[")], t[t.index("[") + 1:-1]
            length = int(size) if size else self.next() % 3 + 1
            if base in ("uint8", "char"):
                return bytes(self.next() % 100 + 1 for _ in range(length))
            return [self.value(base) for _ in range(length)]
        if t == "bool":
            return self.next() % 2 == 1
        if t in self.SIGNED:
            k = self.next() % 100 + 1
            return -k if k % 2 else k
        if t in self.UNSIGNED:
            return self.next() % 100 + 1
        if t in ("float32", "float64"):
            return self.next() + 0.25  # exact in float32
        if t == "string":
            return "s%d" % self.next()
        if t == "time":
            return genpy.Time(1767225600 + self.next(), 1000 * self.next())
        if t == "duration":
            return genpy.Duration(self.next(), 1000 * self.next())
        pkg, name = ("std_msgs", "Header") if t == "Header" else t.split("/")
        cls = getattr(importlib.import_module(pkg + ".msg"), name)
        return self.fill(cls())

    def fill(self, m):
        for slot, t in zip(m.__slots__, m._slot_types):
            setattr(m, slot, self.value(t))
        return m


def _all_types():
    mod, srv = importlib.import_module("rescue_msgs.msg"), importlib.import_module("rescue_msgs.srv")
    types = [getattr(mod, n) for n in MSGS]
    types += [getattr(srv, n + part) for n in SRVS for part in ("Request", "Response")]
    types += [getattr(mod, n + part) for n in ACTIONS for part in ("Goal", "Result", "Feedback")]
    return types


@pytest.mark.parametrize("cls", _all_types(), ids=lambda c: c._type)
def test_every_field_survives_a_round_trip(cls):
    filled = _Filler().fill(cls())
    copy = _round_trip(filled)
    assert copy == filled, "a field changed in the round trip"
    if cls.__slots__:
        default = io.BytesIO()
        cls().serialize(default)
        out = io.BytesIO()
        filled.serialize(out)
        assert out.getvalue() != default.getvalue()
