"""A responder's wearable: builds GPX 1.1 batches (track points, waypoint reports with the rescue extension), keeps
them in a store-and-forward queue on disk (SQLite) while the link is down, and sends them oldest first with
exponential back-off. A batch leaves the queue only when the command post has acknowledged it (2xx); a 4xx other
than 408 / 429 means the command post will never take it: it is moved to the rejected table with the reason, and
the next goes out.

Batch ids are chosen here (device name + a counter persisted with the queue), so a retry after a lost answer is
recognised by the server and stored once.
"""
import dataclasses
import json
import random
import sqlite3
import threading
import time
from xml.etree import ElementTree

import gpxpy.gpx
import requests

from .protocol import RESCUE


def _sub(parent, tag, text=None):
    e = ElementTree.SubElement(parent, "{%s}%s" % (RESCUE, tag))
    if text is not None:
        e.text = str(text)
    return e


def rescue_extension(report):
    """protocol.Report-like dict -> the <rw:RescueWaypoint> element, children in the XSD's order (xml.etree: what
    gpxpy takes as an extension)."""
    root = ElementTree.Element("{%s}RescueWaypoint" % RESCUE)
    if report.get("agent_name") or report.get("agent_team"):
        a = _sub(root, "Agent")
        if report.get("agent_name"):
            _sub(a, "AgentName", report["agent_name"])
        if report.get("agent_team"):
            _sub(a, "AgentTeam", report["agent_team"])
    for f in report.get("fires", []):
        e = _sub(root, "Fire")
        for k, tag in (("description", "FireDescription"), ("proximity", "FireProximity"), ("bearing", "FireBearing")):
            if f.get(k) is not None:
                _sub(e, tag, f[k])
    for b in report.get("blockades", []):
        e = _sub(root, "Blockade")
        for k, tag in (("description", "BlockageDescription"), ("proximity", "BlockageProximity"),
                       ("bearing", "BlockageBearing")):
            if b.get(k) is not None:
                _sub(e, tag, b[k])
    for r in report.get("sound_evidence", []):
        _sub(_sub(root, "VictimSoundEvidence"), "VictimEvidenceRadius", int(r))
    for v in report.get("victims", []):
        e = _sub(root, "Victim")
        for k, tag in (("description", "VictimDescription"), ("survival_time", "VictimSurvivalTime"),
                       ("rescue_time", "VictimRescueTime"), ("proximity", "VictimProximity"),
                       ("bearing", "VictimBearing"), ("depth", "VictimDepth")):
            if v.get(k) is not None:
                _sub(e, tag, v[k])
    for t in report.get("rfids", []):
        e = _sub(root, "RFID")
        for i in t["ids"]:
            _sub(e, "ID", int(i))
        for k, tag in (("proximity", "RFIDProximity"), ("bearing", "RFIDBearing"), ("height", "RFIDHeight")):
            if t.get(k) is not None:
                _sub(e, tag, t[k])
    if report.get("explored_radius") is not None:
        _sub(_sub(root, "Exploration"), "ExploredRadius", int(report["explored_radius"]))
    return root


def gpx_document(agent, points=(), waypoints=()):
    """points: [(t, lat, lon, ele or None)]; waypoints: [dict(t, lat, lon, name, report (dict) or None)] -> bytes of a
    GPX 1.1 document (gpxpy writes it; the rescue extension goes into each waypoint's extensions)."""
    g = gpxpy.gpx.GPX()
    g.creator = "rescue-wearable %s" % agent
    g.nsmap["rw"] = RESCUE
    for w in waypoints:
        p = gpxpy.gpx.GPXWaypoint(w["lat"], w["lon"], elevation=w.get("ele"), name=w.get("name") or None,
                                  time=_dt(w["t"]) if w.get("t") is not None else None)
        if w.get("report"):
            p.extensions.append(rescue_extension(w["report"]))
        g.waypoints.append(p)
    if points:
        trk = gpxpy.gpx.GPXTrack(name=agent)
        seg = gpxpy.gpx.GPXTrackSegment()
        for t, lat, lon, ele in points:
            seg.points.append(gpxpy.gpx.GPXTrackPoint(lat, lon, elevation=ele, time=_dt(t)))
        trk.segments.append(seg)
        g.tracks.append(trk)
    return g.to_xml(version="1.1").encode("utf-8")


def _dt(t):
    import datetime
    return datetime.datetime.fromtimestamp(t, datetime.timezone.utc)


@dataclasses.dataclass
class WearableOptions:
    server: str = "http://127.0.0.1:8470"  # the command post
    token: str = ""
    device: str = "wearable"
    queue: str = "wearable_queue.db"  # the store-and-forward queue (SQLite file)
    timeout: float = 5.0  # s per request
    backoff_min: float = 0.5  # s after the first failure, doubled up to backoff_max, with +-25 % jitter
    backoff_max: float = 30.0
    verify: str = ""  # TLS: a CA bundle to check the command post's certificate against ("" = system CAs)


class Wearable:
    def __init__(self, options: WearableOptions, log=print):
        self.o = options
        self.log = log
        self._db = sqlite3.connect(options.queue, check_same_thread=False, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=FULL")
        self._db.execute("CREATE TABLE IF NOT EXISTS outbox (seq INTEGER PRIMARY KEY, batch_id TEXT UNIQUE, "
                         "created REAL, body BLOB, attempts INTEGER DEFAULT 0)")
        self._db.execute("CREATE TABLE IF NOT EXISTS acked (batch_id TEXT PRIMARY KEY, t REAL, answer TEXT)")
        self._db.execute("CREATE TABLE IF NOT EXISTS rejected (batch_id TEXT PRIMARY KEY, t REAL, status INTEGER, "
                         "answer TEXT, body BLOB)")
        self._db.execute("CREATE TABLE IF NOT EXISTS counter (n INTEGER)")
        if self._db.execute("SELECT COUNT(*) FROM counter").fetchone()[0] == 0:
            self._db.execute("INSERT INTO counter VALUES (0)")
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._session = requests.Session()
        self.backoff = 0.0
        self._next_attempt = 0.0
        self.link_up = None

    # --- the queue ----------------------------------------------------------------------------------------------
    def enqueue(self, body):
        """Stores one GPX document durably; returns its batch id."""
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            n = self._db.execute("SELECT n FROM counter").fetchone()[0] + 1
            self._db.execute("UPDATE counter SET n=?", (n,))
            batch_id = "%s-%d-%08d" % (self.o.device, int(time.time()), n)
            self._db.execute("INSERT INTO outbox (batch_id, created, body) VALUES (?, ?, ?)",
                             (batch_id, time.time(), body))
            self._db.execute("COMMIT")
        self._wake.set()
        return batch_id

    def pending(self):
        with self._lock:
            return self._db.execute("SELECT COUNT(*) FROM outbox").fetchone()[0]

    def oldest_age(self):
        with self._lock:
            r = self._db.execute("SELECT MIN(created) FROM outbox").fetchone()[0]
        return 0.0 if r is None else time.time() - r

    def count(self, table):
        """Batches in "outbox", "acked" or "rejected"."""
        if table not in ("outbox", "acked", "rejected"):
            raise ValueError(table)
        with self._lock:
            return self._db.execute("SELECT COUNT(*) FROM %s" % table).fetchone()[0]

    def acknowledged(self):
        with self._lock:
            return [(b, json.loads(a)) for b, a in self._db.execute("SELECT batch_id, answer FROM acked ORDER BY t")]

    def rejected(self):
        with self._lock:
            return [(b, s, json.loads(a)) for b, s, a in
                    self._db.execute("SELECT batch_id, status, answer FROM rejected ORDER BY t")]

    # --- sending ------------------------------------------------------------------------------------------------
    def send_one(self):
        """Sends the oldest queued batch once. True: it left the queue (acknowledged or rejected for good); False: it
        stays (link down, server busy), or the queue was empty (None)."""
        with self._lock:
            row = self._db.execute("SELECT seq, batch_id, body FROM outbox ORDER BY seq LIMIT 1").fetchone()
        if row is None:
            return None
        seq, batch_id, body = row
        try:
            r = self._session.post(self.o.server.rstrip("/") + "/api/v1/batches", data=body, timeout=self.o.timeout,
                                   headers={"Authorization": "Bearer " + self.o.token, "X-Batch-Id": batch_id,
                                            "Content-Type": "application/gpx+xml"},
                                   verify=self.o.verify or True)
        except requests.RequestException as e:
            self._failed(seq, "link down (%s)" % type(e).__name__)
            return False
        try:
            answer = r.json()
        except ValueError:
            answer = {"error": r.text[:200]}
        if 200 <= r.status_code < 300:
            with self._lock:
                self._db.execute("BEGIN IMMEDIATE")
                self._db.execute("INSERT OR REPLACE INTO acked VALUES (?, ?, ?)", (batch_id, time.time(),
                                                                                   json.dumps(answer)))
                self._db.execute("DELETE FROM outbox WHERE seq=?", (seq,))
                self._db.execute("COMMIT")
            self.backoff, self.link_up = 0.0, True
            acc = answer.get("accepted", {})
            self.log("acknowledged %s%s: %d track points, %d waypoints" % (
                batch_id, " (a retry, stored before)" if answer.get("duplicate") else "", acc.get("track_points", 0),
                acc.get("waypoints", 0)))
            return True
        if r.status_code in (408, 429) or r.status_code >= 500:
            retry = r.headers.get("Retry-After")
            self._failed(seq, "server answered %d: %s" % (r.status_code, answer.get("error", "")),
                         float(retry) if retry and retry.isdigit() else None)
            return False
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            self._db.execute("INSERT OR REPLACE INTO rejected VALUES (?, ?, ?, ?, ?)",
                             (batch_id, time.time(), r.status_code, json.dumps(answer), body))
            self._db.execute("DELETE FROM outbox WHERE seq=?", (seq,))
            self._db.execute("COMMIT")
        self.link_up = True
        self.log("REJECTED %s: %d %s %s" % (batch_id, r.status_code, answer.get("error", ""), "; ".join(
            "line %s: %s" % (p.get("line"), p.get("reason")) for p in answer.get("problems", [])[:3])))
        return True

    def _failed(self, seq, why, retry_after=None):
        with self._lock:
            self._db.execute("UPDATE outbox SET attempts=attempts+1 WHERE seq=?", (seq,))
        self.backoff = min(self.o.backoff_max, max(self.o.backoff_min, self.backoff * 2.0))
        if retry_after:
            self.backoff = max(self.backoff, min(retry_after, self.o.backoff_max))
        if self.link_up is not False:
            self.log("not sent: %s; %d queued, retrying with back-off" % (why, self.pending()))
        self.link_up = False

    def flush(self, deadline=None):
        """Sends until the queue is empty (True) or the deadline passes (False: what is left stays queued); after a
        failure the next attempt waits for the back-off (+-25 % jitter, so that a team's wearables do not retry in
        step after an outage)."""
        while not self._stop.is_set():
            now = time.time()
            if now < self._next_attempt:
                if deadline is not None and self._next_attempt > deadline:
                    self._stop.wait(max(0.0, deadline - now))
                    return self.pending() == 0
                self._stop.wait(self._next_attempt - now)
                continue
            r = self.send_one()
            if r is None:
                return True
            if r is False:
                self._next_attempt = time.time() + self.backoff * random.uniform(0.75, 1.25)
            if deadline is not None and time.time() > deadline:
                return self.pending() == 0
        return self.pending() == 0

    def run_in_background(self):
        """A thread that sends whenever something is queued, until stop_background()."""
        self._bg_stop = threading.Event()

        def loop():
            while not self._bg_stop.is_set() and not self._stop.is_set():
                self.flush(deadline=time.time() + 1.0)
                self._wake.wait(1.0)
                self._wake.clear()
        self._bg = threading.Thread(target=loop, daemon=True)
        self._bg.start()
        return self._bg

    def stop_background(self):
        self._bg_stop.set()
        self._wake.set()
        self._bg.join(10.0)

    def stop(self):
        """Stops every send loop for good (shutdown)."""
        self._stop.set()
        self._wake.set()


def victim_found(t, lat, lon, agent, description="victim found", proximity=None, bearing=None):
    """A "victim found" waypoint report (the Bremen test's civFound)."""
    return dict(t=t, lat=lat, lon=lon, name="civFound",
                report=dict(agent_name=agent, victims=[dict(description=description, proximity=proximity,
                                                            bearing=bearing)]))
