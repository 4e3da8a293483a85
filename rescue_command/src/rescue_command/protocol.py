"""The responders' protocol (thesis 8.2, appendix 10.1; shared/SPEC.md 9): GPX 1.1 documents whose waypoints carry
the rescue extension (<wpt><extensions><rw:RescueWaypoint xmlns:rw="urn:rescue:gpx:1">, protocol/xsd/rescue_gpx.xsd).

parse_batch() takes the raw bytes of one batch and returns a Batch (track points, waypoints with their parsed rescue
reports) or raises ProtocolError with every problem found, each with its line. The document is parsed by lxml with
entity expansion, DTD loading and network access off, and a document with a DOCTYPE is refused outright (billion
laughs, external entities); each rescue extension is validated against the corrected XSD with xmlschema.

What is refused (ProtocolError, the server's 422): not XML, not GPX 1.1 (GPX 1.0 included), coordinates that are
not numbers or outside [-90, 90] x [-180, 180], times that do not parse, a track whose times go backwards, a rescue
extension the XSD rejects, an element of the rescue namespace that is not a RescueWaypoint. Extensions of other
namespaces (Garmin's heart rate, gpxpy's tests) are GPX's business and are ignored (counted in foreign_extensions).
"""
import dataclasses
import datetime
import math
import os
from typing import List, Optional

import xmlschema
from lxml import etree

GPX11 = "http://www.topografix.com/GPX/1/1"
GPX10 = "http://www.topografix.com/GPX/1/0"
RESCUE = "urn:rescue:gpx:1"
XSD_PATH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "xsd", "rescue_gpx.xsd")
if not os.path.exists(XSD_PATH):  # source tree: rescue_command/protocol/xsd
    XSD_PATH = os.path.join(os.path.dirname(__file__), "..", "..", "protocol", "xsd", "rescue_gpx.xsd")

_schema = None


def schema():
    """The corrected rescue XSD, loaded once (xmlschema; no network: the schema imports nothing)."""
    global _schema
    if _schema is None:
        _schema = xmlschema.XMLSchema(os.path.normpath(XSD_PATH))
    return _schema


@dataclasses.dataclass
class Problem:
    line: Optional[int]
    reason: str

    def __str__(self):
        return ("line %d: %s" % (self.line, self.reason)) if self.line else self.reason


class ProtocolError(ValueError):
    def __init__(self, problems: List[Problem]):
        self.problems = problems
        super().__init__("; ".join(str(p) for p in problems))


@dataclasses.dataclass
class TrackPoint:
    t: Optional[float]  # s since the epoch (UTC), None when the point has no <time>
    lat: float
    lon: float
    ele: float  # m, NaN when absent
    line: int
    track: int = 0  # index of the <trk> in the document


@dataclasses.dataclass
class Rfid:
    ids: List[str]  # decimal strings: xsd:integer may exceed 64 bit
    proximity: Optional[int] = None  # m
    bearing: Optional[int] = None  # deg clockwise from true north
    height: Optional[int] = None  # m above ground


@dataclasses.dataclass
class Report:
    """The rescue extension of one waypoint; distances in m, bearings in degrees from north, times in minutes."""
    agent_name: Optional[str] = None
    agent_team: Optional[str] = None
    fires: list = dataclasses.field(default_factory=list)  # dicts: description, proximity, bearing
    blockades: list = dataclasses.field(default_factory=list)  # dicts: description, proximity, bearing
    sound_evidence: list = dataclasses.field(default_factory=list)  # radii, m
    victims: list = dataclasses.field(default_factory=list)  # dicts: description, survival_time, rescue_time,
    #                                                          proximity, bearing, depth
    rfids: List[Rfid] = dataclasses.field(default_factory=list)
    explored_radius: Optional[int] = None

    def to_dict(self):
        return dataclasses.asdict(self)

    @staticmethod
    def from_dict(d):
        d = dict(d)
        d["rfids"] = [Rfid(**r) for r in d.get("rfids", [])]
        return Report(**d)


@dataclasses.dataclass
class Waypoint:
    t: Optional[float]
    lat: float
    lon: float
    ele: float
    name: str
    line: int
    report: Optional[Report] = None  # None: a plain GPX waypoint
    extension_xml: str = ""  # the RescueWaypoint element as received (for the store and the exports)


@dataclasses.dataclass
class Batch:
    creator: str
    track_points: List[TrackPoint]
    waypoints: List[Waypoint]
    foreign_extensions: int = 0
    untimed_points: int = 0


def _parser():
    # No entities, no DTD, no network; lxml's default depth limit (no huge_tree) bounds nesting and text sizes.
    return etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
                           huge_tree=False, remove_comments=True, remove_pis=True)


def parse_time(text):
    """ISO 8601 as GPX writes it (Z or an offset; none: UTC) -> s since the epoch."""
    s = text.strip()
    if s.endswith("Z") or s.endswith("z"):
        s = s[:-1] + "+00:00"
    t = datetime.datetime.fromisoformat(s)
    if t.tzinfo is None:
        t = t.replace(tzinfo=datetime.timezone.utc)
    return t.timestamp()


def _q(tag, ns=GPX11):
    return "{%s}%s" % (ns, tag)


def _coords(el, problems):
    try:
        lat, lon = float(el.get("lat")), float(el.get("lon"))
    except (TypeError, ValueError):
        problems.append(Problem(el.sourceline, "<%s> needs numeric lat and lon attributes" % etree.QName(el).localname))
        return None
    if not (math.isfinite(lat) and math.isfinite(lon) and -90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
        problems.append(Problem(el.sourceline, "lat %s, lon %s outside the WGS84 range" % (lat, lon)))
        return None
    ele = float("nan")
    e = el.find(_q("ele"))
    if e is not None and e.text:
        try:
            ele = float(e.text)
        except ValueError:
            problems.append(Problem(e.sourceline, "<ele> '%s' is not a number" % e.text.strip()[:40]))
    return lat, lon, ele


def _time(el, problems):
    e = el.find(_q("time"))
    if e is None or not (e.text or "").strip():
        return None
    try:
        return parse_time(e.text)
    except ValueError:
        problems.append(Problem(e.sourceline, "<time> '%s' is not an ISO 8601 time" % e.text.strip()[:40]))
        return None


def _text(el, tag):
    e = el.find(_q(tag, RESCUE))
    return None if e is None or e.text is None else e.text.strip()


def _int(el, tag):
    v = _text(el, tag)
    return None if v is None else int(v)


def _report(ext):
    r = Report()
    a = ext.find(_q("Agent", RESCUE))
    if a is not None:
        r.agent_name, r.agent_team = _text(a, "AgentName"), _text(a, "AgentTeam")
    for f in ext.findall(_q("Fire", RESCUE)):
        r.fires.append(dict(description=_text(f, "FireDescription"), proximity=_int(f, "FireProximity"),
                            bearing=_int(f, "FireBearing")))
    for b in ext.findall(_q("Blockade", RESCUE)):
        r.blockades.append(dict(description=_text(b, "BlockageDescription"), proximity=_int(b, "BlockageProximity"),
                                bearing=_int(b, "BlockageBearing")))
    for s in ext.findall(_q("VictimSoundEvidence", RESCUE)):
        r.sound_evidence.append(_int(s, "VictimEvidenceRadius"))
    for v in ext.findall(_q("Victim", RESCUE)):
        r.victims.append(dict(description=_text(v, "VictimDescription"), survival_time=_int(v, "VictimSurvivalTime"),
                              rescue_time=_int(v, "VictimRescueTime"), proximity=_int(v, "VictimProximity"),
                              bearing=_int(v, "VictimBearing"), depth=_int(v, "VictimDepth")))
    for t in ext.findall(_q("RFID", RESCUE)):
        r.rfids.append(Rfid(ids=[str(int(i.text)) for i in t.findall(_q("ID", RESCUE))],
                            proximity=_int(t, "RFIDProximity"), bearing=_int(t, "RFIDBearing"),
                            height=_int(t, "RFIDHeight")))
    x = ext.find(_q("Exploration", RESCUE))
    if x is not None:
        r.explored_radius = _int(x, "ExploredRadius")
    return r


def _extensions(wpt, problems):
    """(report or None, its XML, foreign extension count) of one waypoint."""
    ext = wpt.find(_q("extensions"))
    if ext is None:
        return None, "", 0
    report, xml, foreign = None, "", 0
    for child in ext:
        if not isinstance(child.tag, str):
            continue
        q = etree.QName(child)
        if q.namespace != RESCUE:
            foreign += 1
            continue
        if q.localname != "RescueWaypoint":
            problems.append(Problem(child.sourceline, "unknown element %s in the rescue namespace (expected "
                                    "RescueWaypoint)" % q.localname))
            continue
        if report is not None:
            problems.append(Problem(child.sourceline, "a waypoint carries one RescueWaypoint, this is a second"))
            continue
        errors = list(schema().iter_errors(child))
        if errors:
            for e in errors[:5]:
                line = getattr(e.elem, "sourceline", None) if e.elem is not None else None
                problems.append(Problem(line or child.sourceline, "RescueWaypoint: %s" % (e.reason or e.message)))
            continue
        report = _report(child)
        xml = etree.tostring(child, encoding="unicode")
    return report, xml, foreign


def parse_batch(data: bytes) -> Batch:
    """One GPX 1.1 document -> Batch; ProtocolError listing every problem (with its line) otherwise."""
    if not data or not data.strip():
        raise ProtocolError([Problem(None, "empty body: a GPX 1.1 document was expected")])
    try:
        root = etree.fromstring(data, _parser())
    except etree.XMLSyntaxError as e:
        raise ProtocolError([Problem(e.lineno, "not well-formed XML: %s" % e.msg)])
    doc = root.getroottree().docinfo
    if doc.doctype or doc.internalDTD is not None or doc.externalDTD is not None:
        raise ProtocolError([Problem(1, "a DOCTYPE is not accepted (entities and external DTDs are refused)")])
    q = etree.QName(root)
    if q.localname != "gpx":
        raise ProtocolError([Problem(root.sourceline, "the root element is <%s>, not <gpx>" % q.localname)])
    if q.namespace == GPX10 or root.get("version") == "1.0":
        raise ProtocolError([Problem(root.sourceline, "GPX 1.0 is not accepted: send GPX 1.1 "
                                     "(namespace %s)" % GPX11)])
    if q.namespace != GPX11 or root.get("version") != "1.1":
        raise ProtocolError([Problem(root.sourceline, "not a GPX 1.1 document: namespace %s, version %s (expected "
                                     "%s, 1.1)" % (q.namespace, root.get("version"), GPX11))])
    problems = []
    batch = Batch(creator=root.get("creator") or "", track_points=[], waypoints=[])
    for wpt in root.findall(_q("wpt")):
        c = _coords(wpt, problems)
        t = _time(wpt, problems)
        report, xml, foreign = _extensions(wpt, problems)
        batch.foreign_extensions += foreign
        if c is None:
            continue
        name = wpt.find(_q("name"))
        batch.waypoints.append(Waypoint(t=t, lat=c[0], lon=c[1], ele=c[2], line=wpt.sourceline,
                                        name=(name.text or "").strip() if name is not None else "",
                                        report=report, extension_xml=xml))
    for k, trk in enumerate(root.findall(_q("trk"))):
        last = None
        for seg in trk.findall(_q("trkseg")):
            for p in seg.findall(_q("trkpt")):
                c = _coords(p, problems)
                t = _time(p, problems)
                if c is None:
                    continue
                if t is None:
                    batch.untimed_points += 1
                elif last is not None and t < last[0]:
                    problems.append(Problem(p.sourceline, "track time goes backwards: %s after %s (line %d)" % (
                        _iso(t), _iso(last[0]), last[1])))
                if t is not None:
                    last = (t, p.sourceline)
                batch.track_points.append(TrackPoint(t=t, lat=c[0], lon=c[1], ele=c[2], line=p.sourceline, track=k))
    if problems:
        raise ProtocolError(problems)
    return batch


def _iso(t):
    return datetime.datetime.fromtimestamp(t, datetime.timezone.utc).isoformat().replace("+00:00", "Z")


def iso_time(t):
    """s since the epoch -> the ISO 8601 UTC form GPX writes."""
    return _iso(t)
