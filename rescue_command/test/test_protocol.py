"""The GPX rescue protocol: SPEC 9.3's valid and invalid documents, real GPX files (gpxpy's test files, Apache-2.0,
test/data/README.md), the classic XML attacks, and the wearable's own documents read back."""
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
from rescue_command import protocol  # noqa: E402
from rescue_command.wearable import gpx_document, victim_found  # noqa: E402

DATA = os.path.join(os.path.dirname(__file__), "data")
HEAD = ('<?xml version="1.0" encoding="UTF-8"?>\n<gpx version="1.1" creator="test" '
        'xmlns="http://www.topografix.com/GPX/1/1" xmlns:rw="urn:rescue:gpx:1">\n')


def wpt(ext, lat="37.4806", lon="-122.1820"):
    return (HEAD + '<wpt lat="%s" lon="%s"><time>2026-12-21T10:00:00Z</time><name>w</name><extensions>'
            '<rw:RescueWaypoint>%s</rw:RescueWaypoint></extensions></wpt>\n</gpx>\n' % (lat, lon, ext)).encode()


def read(name):
    with open(os.path.join(DATA, name), "rb") as f:
        return f.read()


def test_spec_victim_with_exploration_validates():
    b = protocol.parse_batch(wpt("<rw:Victim><rw:VictimProximity>5</rw:VictimProximity><rw:VictimBearing>90"
                                 "</rw:VictimBearing></rw:Victim><rw:Exploration><rw:ExploredRadius>20"
                                 "</rw:ExploredRadius></rw:Exploration>"))
    assert len(b.waypoints) == 1
    r = b.waypoints[0].report
    assert r.victims == [dict(description=None, survival_time=None, rescue_time=None, proximity=5, bearing=90,
                              depth=None)]
    assert r.explored_radius == 20
    assert b.waypoints[0].t == pytest.approx(1797847200.0)  # date -u -d 2026-12-21T10:00:00Z +%s


def test_spec_blockade_with_blockage_children_validates():
    b = protocol.parse_batch(wpt("<rw:Blockade><rw:BlockageDescription>rubble</rw:BlockageDescription>"
                                 "<rw:BlockageProximity>3</rw:BlockageProximity></rw:Blockade>"))
    assert b.waypoints[0].report.blockades == [dict(description="rubble", proximity=3, bearing=None)]


def test_spec_exploration_without_radius_fails_with_its_line():
    with pytest.raises(protocol.ProtocolError) as e:
        protocol.parse_batch(wpt("<rw:Exploration></rw:Exploration>"))
    assert e.value.problems[0].line == 3
    assert "ExploredRadius" in str(e.value) or "content" in str(e.value)


def test_rfid_ids_beyond_64_bit_and_order_enforced():
    big = "340282366920938463463374607431768211457"  # > 2^128
    b = protocol.parse_batch(wpt("<rw:RFID><rw:ID>%s</rw:ID><rw:ID>7</rw:ID><rw:RFIDProximity>1</rw:RFIDProximity>"
                                 "</rw:RFID>" % big))
    assert b.waypoints[0].report.rfids[0].ids == [big, "7"]
    # The XSD's sequence: Victim before RFID; reversed is refused.
    with pytest.raises(protocol.ProtocolError):
        protocol.parse_batch(wpt("<rw:RFID><rw:ID>1</rw:ID></rw:RFID><rw:Victim/>"))
    with pytest.raises(protocol.ProtocolError):  # a bearing that is not an integer
        protocol.parse_batch(wpt("<rw:Fire><rw:FireBearing>east</rw:FireBearing></rw:Fire>"))


def test_unknown_element_in_the_rescue_namespace_is_refused():
    with pytest.raises(protocol.ProtocolError) as e:
        protocol.parse_batch(wpt("<rw:Earthquake>8</rw:Earthquake>"))
    assert "Earthquake" in str(e.value)
    doc = HEAD + '<wpt lat="1" lon="2"><extensions><rw:Victims/></extensions></wpt></gpx>'
    with pytest.raises(protocol.ProtocolError) as e:
        protocol.parse_batch(doc.encode())
    assert "unknown element Victims" in str(e.value)


def test_real_gpx11_files_parse_and_foreign_extensions_are_ignored():
    b = protocol.parse_batch(read("gpx1.1_with_all_fields.gpx"))
    assert len(b.waypoints) == 2 and len(b.track_points) == 1
    assert b.waypoints[0].lat == pytest.approx(12.3) and b.waypoints[0].ele == pytest.approx(75.1)
    assert b.waypoints[0].report is None
    b = protocol.parse_batch(read("gpx1.1_with_extensions.gpx"))
    assert b.foreign_extensions == 2 and b.waypoints[0].report is None
    b = protocol.parse_batch(read("gpx_with_garmin_extension.gpx"))
    assert b.foreign_extensions == 1
    b = protocol.parse_batch(read("track-with-empty-segment.gpx"))
    assert len(b.track_points) == 9
    assert all(b.track_points[i].t <= b.track_points[i + 1].t for i in range(8))


def test_gpx10_and_documents_without_the_gpx11_namespace_are_refused():
    for name in ("gpx1.0_with_all_fields.gpx", "Mojstrovka.gpx", "cerknicko-without-times.gpx"):
        with pytest.raises(protocol.ProtocolError) as e:
            protocol.parse_batch(read(name))
        assert "GPX 1.0" in str(e.value), name
    with pytest.raises(protocol.ProtocolError) as e:  # <gpx> with no namespace or version, behind a BOM
        protocol.parse_batch(read("unicode_with_bom.gpx"))
    assert "not a GPX 1.1 document" in str(e.value)


def test_time_going_backwards_and_bad_coordinates_each_with_their_line():
    doc = (HEAD + '<trk><trkseg>\n<trkpt lat="1" lon="2"><time>2026-12-21T10:00:05Z</time></trkpt>\n'
           '<trkpt lat="1" lon="2"><time>2026-12-21T10:00:01Z</time></trkpt>\n'
           '<trkpt lat="91" lon="2"><time>2026-12-21T10:00:09Z</time></trkpt>\n'
           '<trkpt lat="x" lon="2"/>\n</trkseg></trk></gpx>').encode()
    with pytest.raises(protocol.ProtocolError) as e:
        protocol.parse_batch(doc)
    lines = {p.line: p.reason for p in e.value.problems}
    assert "backwards" in lines[5]
    assert "outside the WGS84 range" in lines[6]
    assert "numeric lat and lon" in lines[7]


def test_attacks_are_refused_without_expanding_anything():
    laughs = ('<?xml version="1.0"?><!DOCTYPE gpx [<!ENTITY a "aaaaaaaaaa">'
              + "".join('<!ENTITY %s "%s">' % (chr(98 + i), ("&%s;" % chr(97 + i)) * 10) for i in range(8))
              + ']><gpx version="1.1" xmlns="http://www.topografix.com/GPX/1/1"><wpt lat="1" lon="2"><name>&i;</name>'
              '</wpt></gpx>').encode()
    with pytest.raises(protocol.ProtocolError) as e:
        protocol.parse_batch(laughs)
    assert "DOCTYPE" in str(e.value) or "entit" in str(e.value).lower()
    xxe = ('<?xml version="1.0"?><!DOCTYPE gpx [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
           '<gpx version="1.1" xmlns="http://www.topografix.com/GPX/1/1"><wpt lat="1" lon="2"><name>&x;</name></wpt>'
           '</gpx>').encode()
    with pytest.raises(protocol.ProtocolError) as e:
        protocol.parse_batch(xxe)
    assert "root:" not in str(e.value)
    deep = (HEAD + '<wpt lat="1" lon="2"><extensions>' + "<a>" * 100000 + "</a>" * 100000
            + "</extensions></wpt></gpx>").encode()
    with pytest.raises(protocol.ProtocolError) as e:
        protocol.parse_batch(deep)
    assert "well-formed" in str(e.value)
    for bad in (b"", b"   ", b"\xff\xfe\x00garbage", HEAD.encode() + b"<wpt lat='1' lon='2'><name>\xc3\x28</name>"):
        with pytest.raises(protocol.ProtocolError):
            protocol.parse_batch(bad)


def test_the_wearables_documents_round_trip():
    t0 = 1798797600.0
    doc = gpx_document("responder1", points=[(t0, 37.48, -122.18, None), (t0 + 1, 37.48001, -122.18, 10.0)],
                       waypoints=[victim_found(t0 + 2, 37.4801, -122.1801, "responder1", proximity=3, bearing=270),
                                  dict(t=t0 + 3, lat=37.48, lon=-122.18, name="tag",
                                       report=dict(rfids=[dict(ids=["123456789012345678901"], proximity=1)],
                                                   blockades=[dict(description="door jammed")],
                                                   fires=[dict(description="smoke", bearing=10)],
                                                   sound_evidence=[15], explored_radius=5))])
    b = protocol.parse_batch(doc)
    assert [round(p.t - t0) for p in b.track_points] == [0, 1]
    assert b.waypoints[0].name == "civFound"
    assert b.waypoints[0].report.agent_name == "responder1"
    assert b.waypoints[0].report.victims[0]["bearing"] == 270
    r = b.waypoints[1].report
    assert r.rfids[0].ids == ["123456789012345678901"] and r.sound_evidence == [15] and r.explored_radius == 5
    assert r.blockades[0]["description"] == "door jammed" and r.fires[0]["bearing"] == 10
    assert "RescueWaypoint" in b.waypoints[1].extension_xml
