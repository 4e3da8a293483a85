"""The ingest server over loopback HTTP and the wearable client against it: every answer the protocol promises
(201, a retry stored once, 401, 400, 409, 413, 415, 422 with lines, 429, 503 on a full store with nothing
acknowledged lost), the map conversion and the outlier filters, the client's store-and-forward queue through an
outage, and a restart of the server on the same store."""
import math
import os
import socket
import subprocess
import sys
import time

import pytest
import requests

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
from rescue_command.geo import MapFrame  # noqa: E402
from rescue_command.server import Ingest, ServerOptions, ServerThread, load_devices, make_app  # noqa: E402
from rescue_command.store import MissionStore  # noqa: E402
from rescue_command.wearable import Wearable, WearableOptions, gpx_document, victim_found  # noqa: E402

ORIGIN = MapFrame(37.4806, -122.1820, 10.0)  # the demo scenario's geo_origin
DEVICES = [{"device": "vest-1", "token": "s3cret-1", "agent": "responder1"},
           {"device": "vest-2", "token": "s3cret-2", "agent": "responder2"}]
T0 = 1797847200.0


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


class Post:
    def __init__(self, tmp_path, frame=ORIGIN, **options):
        self.db = str(tmp_path / "mission.db")
        self.store = MissionStore(self.db, max_page_count=options.pop("max_page_count", None))
        self.options = ServerOptions(port=options.pop("port", 0), **options)
        self.committed = []
        self.ingest = Ingest(self.store, frame, self.options,
                             on_commit=lambda agent, pts, wps: self.committed.append((agent, pts, wps)))
        self.server = ServerThread(make_app(self.ingest, load_devices(DEVICES), self.options), self.options).start()
        self.url = self.server.url()

    def post(self, body, batch_id="b1", token="s3cret-1", ctype="application/gpx+xml"):
        headers = {"Content-Type": ctype}
        if token is not None:
            headers["Authorization"] = "Bearer " + token
        if batch_id is not None:
            headers["X-Batch-Id"] = batch_id
        return requests.post(self.url + "/api/v1/batches", data=body, headers=headers, timeout=10)

    def close(self):
        self.server.stop()
        self.store.close()


@pytest.fixture
def post(tmp_path):
    p = Post(tmp_path)
    yield p
    p.close()


def walk(n, t0=T0, speed=1.0, east=0.0):
    """n fixes one second apart walking north at `speed` m/s from (east, 0) in the map."""
    out = []
    for i in range(n):
        lat, lon = ORIGIN.to_wgs84(east, speed * i)
        out.append((t0 + i, lat, lon, None))
    return out


def test_a_batch_is_stored_converted_and_a_retry_stored_once(post):
    lat, lon = ORIGIN.to_wgs84(3.0, 4.0)
    body = gpx_document("responder1", walk(5), [victim_found(T0 + 5, lat, lon, "responder1", proximity=2)])
    r = post.post(body, "b1")
    assert r.status_code == 201, r.text
    a = r.json()
    assert a["accepted"] == {"track_points": 5, "waypoints": 1, "rfid_observations": 0}
    track = post.store.track("responder1")
    assert [round(p["y"], 6) for p in track] == [0.0, 1.0, 2.0, 3.0, 4.0]
    w = post.store.waypoints("responder1")[0]
    assert (w["x"], w["y"]) == (pytest.approx(3.0, abs=1e-6), pytest.approx(4.0, abs=1e-6))
    assert w["report"]["victims"][0]["proximity"] == 2
    assert len(post.committed) == 1
    # The answer was lost, the client sends again: the first answer, nothing stored twice, nothing republished.
    r = post.post(body, "b1")
    assert r.status_code == 200 and r.json()["duplicate"] is True
    assert r.json()["accepted"] == a["accepted"]
    assert len(post.store.track("responder1")) == 5 and len(post.committed) == 1
    # The same id with another body is a client bug, not a retry.
    r = post.post(gpx_document("responder1", walk(2, t0=T0 + 100)), "b1")
    assert r.status_code == 409


def test_tokens_batch_ids_and_content_types(post):
    body = gpx_document("responder1", walk(2))
    r = post.post(body, token=None)
    assert r.status_code == 401 and "Bearer" in r.headers["WWW-Authenticate"]
    assert post.post(body, token="wrong").status_code == 401
    assert post.post(body, batch_id=None).status_code == 400
    assert post.post(body, batch_id="has spaces/and slashes").status_code == 400
    assert post.post(body, ctype="application/json").status_code == 415
    assert post.store.counts()["batches"] == 0
    # The token decides the agent: vest-2's batch is responder2's.
    assert post.post(body, "v2-1", token="s3cret-2").status_code == 201
    assert [a["name"] for a in post.store.agents()] == ["responder2"]


def test_invalid_documents_get_422_with_line_and_reason(post):
    doc = ('<?xml version="1.0"?>\n<gpx version="1.1" xmlns="http://www.topografix.com/GPX/1/1" '
           'xmlns:rw="urn:rescue:gpx:1">\n<wpt lat="37.4806" lon="-122.182"><extensions>\n'
           '<rw:RescueWaypoint><rw:Exploration/></rw:RescueWaypoint></extensions></wpt></gpx>').encode()
    r = post.post(doc, "bad-1")
    assert r.status_code == 422
    p = r.json()["problems"][0]
    assert p["line"] == 4 and "RescueWaypoint" in p["reason"]
    gpx10 = open(os.path.join(os.path.dirname(__file__), "data", "Mojstrovka.gpx"), "rb").read()
    r = post.post(gpx10, "bad-2")
    assert r.status_code == 422 and "GPX 1.0" in r.json()["problems"][0]["reason"]
    # A waypoint in Freiburg, 9000 km from the mission's origin in California, refuses the batch.
    r = post.post(gpx_document("responder1", [], [victim_found(T0, 47.99, 7.85, "responder1")]), "bad-3")
    assert r.status_code == 422 and "mission area" in r.json()["problems"][0]["reason"]
    assert post.store.counts()["batches"] == 0 and not post.committed


def test_outlier_fixes_are_dropped_and_counted(post):
    pts = walk(4)
    jump = ORIGIN.to_wgs84(50.0, 3.5)  # 50 m east within half a second: 100 m/s
    pts.insert(3, (T0 + 2.5, jump[0], jump[1], None))
    far = ORIGIN.to_wgs84(0.0, 9000.0)
    pts.append((T0 + 10, far[0], far[1], None))
    r = post.post(gpx_document("responder1", pts), "o1")
    assert r.status_code == 201
    a = r.json()
    assert a["accepted"]["track_points"] == 4
    assert a["dropped"] == {"untimed": 0, "outside_area": 1, "too_fast": 1}
    # The speed check carries across batches: a fix 40 m on one second after the last accepted one is dropped.
    nxt = ORIGIN.to_wgs84(0.0, 43.0)
    r = post.post(gpx_document("responder1", [(T0 + 4, nxt[0], nxt[1], None)]), "o2")
    assert r.json()["dropped"]["too_fast"] == 1


def test_body_limit_and_rate_limit(tmp_path):
    p = Post(tmp_path, max_body_bytes=4096, rate_per_s=1.0, rate_burst=3)
    try:
        big = gpx_document("responder1", walk(200))
        assert len(big) > 4096
        r = p.post(big, "big")
        assert r.status_code == 413

        def endless():  # chunked, no Content-Length: the limit must hold while reading, and quickly
            for _ in range(20000):
                yield b"<a>" * 1000
        t0 = time.time()
        try:  # the answer is 413, or the server closes the connection under a client still sending
            r = requests.post(p.url + "/api/v1/batches", data=endless(), timeout=30, headers={
                "Authorization": "Bearer s3cret-1", "X-Batch-Id": "stream", "Content-Type": "application/gpx+xml"})
            assert r.status_code == 413
        except requests.ConnectionError:
            pass
        assert time.time() - t0 < 10.0 and p.store.counts()["batches"] == 0
        codes = [p.post(gpx_document("responder1", walk(1, t0=T0 + i)), "r%d" % i).status_code for i in range(5)]
        assert codes[:1] == [201] and codes[-1] == 429  # the two 413s took the first tokens
        r = p.post(gpx_document("responder1", walk(1, t0=T0 + 50)), "r50")
        assert r.status_code == 429 and int(r.headers["Retry-After"]) >= 1
        assert p.post(gpx_document("responder1", walk(1)), "other", token="s3cret-2").status_code == 201  # per device
    finally:
        p.close()


def test_a_full_store_answers_503_and_keeps_what_it_acknowledged(tmp_path):
    p = Post(tmp_path, max_page_count=40, rate_burst=1000)  # 160 kB of 4 kB pages: a few batches, then SQLITE_FULL
    try:
        acked, full = [], 0
        for i in range(60):
            r = p.post(gpx_document("responder1", walk(40, t0=T0 + 40 * i)), "f%d" % i)
            if r.status_code == 201:
                acked.append(r.json())
            else:
                assert r.status_code == 503 and "full" in r.json()["error"], r.text
                assert r.headers.get("Retry-After")
                full += 1
        assert acked and full
        assert p.server.loop.is_running()
        stored = set(p.store.batch_ids())
        assert {a["batch_id"] for a in acked} == stored  # nothing acknowledged is lost, nothing refused is kept
        assert len(p.store.track("responder1")) == sum(a["accepted"]["track_points"] for a in acked)
    finally:
        p.close()


def test_the_wearable_queues_through_an_outage_and_nothing_is_lost_or_doubled(tmp_path):
    port = free_port()
    w = Wearable(WearableOptions(server="http://127.0.0.1:%d" % port, token="s3cret-1", device="vest-1",
                                 queue=str(tmp_path / "queue.db"), timeout=2.0, backoff_min=0.05, backoff_max=0.2),
                 log=lambda s: None)
    ids = [w.enqueue(gpx_document("responder1", walk(3, t0=T0 + 3 * i))) for i in range(4)]
    assert w.flush(deadline=time.time() + 1.0) is False  # nobody listening: all stay queued
    assert w.pending() == 4 and w.link_up is False
    p = Post(tmp_path, port=port)
    try:
        bad = gpx_document("responder1", [], [victim_found(T0, 47.99, 7.85, "responder1")])  # outside the area
        ids.append(w.enqueue(bad))
        ids.append(w.enqueue(gpx_document("responder1", walk(3, t0=T0 + 12))))
        assert w.flush(deadline=time.time() + 20.0)
        assert w.pending() == 0
        assert [b for b, _ in w.acknowledged()] == ids[:4] + ids[5:]
        assert [(b, s) for b, s, _ in w.rejected()] == [(ids[4], 422)]
        assert set(p.store.batch_ids()) == set(ids[:4] + ids[5:])
        assert len(p.store.track("responder1")) == 15
        # The server restarts on the same store; an answer that was lost makes the client send a batch again.
        p.server.stop()
        p.server = ServerThread(make_app(p.ingest, load_devices(DEVICES), p.options), p.options).start()
        body = gpx_document("responder1", walk(3, t0=T0 + 3))
        w._db.execute("INSERT INTO outbox (batch_id, created, body) VALUES (?, ?, ?)", (ids[1], time.time(), body))
        assert w.flush(deadline=time.time() + 10.0)
        assert w.acknowledged()[-1][1]["duplicate"] is True
        assert len(p.store.track("responder1")) == 15
    finally:
        p.close()


def test_the_store_reopens_with_everything_and_refuses_a_newer_schema(tmp_path):
    p = Post(tmp_path)
    lat, lon = ORIGIN.to_wgs84(1.0, 1.0)
    tag = dict(t=T0 + 1, lat=lat, lon=lon, name="tag",
               report=dict(rfids=[dict(ids=["1152921504606846976", "42"], proximity=0)]))
    assert p.post(gpx_document("responder1", walk(2), [tag]), "s1").status_code == 201
    p.close()
    s = MissionStore(p.db)
    assert s.version() == 1
    obs = s.rfid_observations("responder1")
    assert [o["tag_id"] for o in obs] == ["1152921504606846976", "42"]
    assert math.hypot(obs[0]["x"] - 1.0, obs[0]["y"] - 1.0) < 1e-6
    s._db.execute("UPDATE schema_versions SET version=99 WHERE component='command_post'")
    s.close()
    with pytest.raises(RuntimeError, match="newer"):
        MissionStore(p.db)


def test_the_cli_replays_a_real_track_through_the_server(tmp_path):
    """rescue-wearable replay of a real recorded GPX 1.1 track (Aachen, 9 fixes, gpxpy's test file), the mission's
    origin at its first fix, the speed limit a cyclist's (its fastest leg is 4.5 m/s): acknowledged, every fix stored,
    in order, converted to the map."""
    p = Post(tmp_path, frame=MapFrame(50.7772126, 6.0819695), max_speed=6.0)
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        r = subprocess.run([sys.executable, os.path.join(here, "..", "scripts", "rescue-wearable"), "--server", p.url,
                            "--token", "s3cret-1", "--device", "vest-1", "--queue", str(tmp_path / "q.db"),
                            "--wait", "10", "replay", os.path.join(here, "data", "track-with-empty-segment.gpx"),
                            "--speed", "200", "--batch-seconds", "10"],
                           env=dict(os.environ, PYTHONPATH=os.path.join(here, "..", "src")), capture_output=True,
                           text=True, timeout=60)
        assert r.returncode == 0, r.stdout + r.stderr
        assert "acknowledged" in r.stdout
        acked = [a for a in p.store.batch_ids()]
        assert len(acked) >= 2  # 30 s of track in batches of 10 s
        track = p.store.track("responder1")
        assert len(track) == 9
        assert track[0]["x"] == pytest.approx(0.0, abs=1e-6) and track[0]["y"] == pytest.approx(0.0, abs=1e-6)
        assert all(b["t"] >= a["t"] for a, b in zip(track, track[1:]))
        status = subprocess.run([sys.executable, os.path.join(here, "..", "scripts", "rescue-wearable"), "--queue",
                                 str(tmp_path / "q.db"), "status"], env=dict(os.environ, PYTHONPATH=os.path.join(
                                     here, "..", "src")), capture_output=True, text=True, timeout=30)
        assert status.stdout.startswith("pending 0")
    finally:
        p.close()


class FakeStatus:
    """A status source as the ROS bridge provides one, recording the reviews it is asked for."""
    version = 1

    def __init__(self):
        self.reviews = []

    def status(self):
        return {"t": 0.0, "map": None, "agents": [], "tracks": {"zerg1": [[0.0, 0.0], [1.0, 0.0]]}, "tags": [],
                "victims": [{"id": 7, "x": 1.0, "y": 2.0, "state": 0, "agents": ["zerg1"], "confidence": 0.8,
                             "first_seen": T0, "detections": 1, "crops": [[True, False]]}], "reports": []}

    def map_png(self):
        return None

    def crop(self, vid, n, kind):
        return b"\x89PNG fake" if (vid, n, kind) == (7, 0, "color") else None

    def review(self, vid, action, note, commander):
        self.reviews.append((vid, action, note, commander))
        return True, "victim %d %s" % (vid, "confirmed" if action == 1 else "discarded")


def test_the_status_api_reviews_only_with_a_commanders_token(tmp_path):
    store = MissionStore(str(tmp_path / "m.db"))
    opts = ServerOptions(port=0)
    fake = FakeStatus()
    server = ServerThread(make_app(Ingest(store, ORIGIN, opts), load_devices(DEVICES), opts, fake,
                                   {"cmd-token": "incident-commander"}), opts).start()
    url = server.url()
    try:
        page = requests.get(url + "/", timeout=5)
        assert page.status_code == 200 and "Rescue command post" in page.text
        assert requests.get(url + "/static/app.js", timeout=5).status_code == 200
        assert requests.get(url + "/static/../store.py", timeout=5).status_code == 404
        assert requests.get(url + "/api/v1/status", timeout=5).json()["victims"][0]["id"] == 7
        assert requests.get(url + "/api/v1/victims/7/0/color.png", timeout=5).content == b"\x89PNG fake"
        assert requests.get(url + "/api/v1/victims/7/0/thermal.png", timeout=5).status_code == 404
        assert requests.get(url + "/api/v1/map.png", timeout=5).status_code == 404
        body = {"action": "confirm", "note": "seen"}
        r = requests.post(url + "/api/v1/victims/7/review", json=body, timeout=5)
        assert r.status_code == 401
        r = requests.post(url + "/api/v1/victims/7/review", json=body, timeout=5,
                          headers={"Authorization": "Bearer s3cret-1"})  # a wearable's token is not a commander's
        assert r.status_code == 401 and fake.reviews == []
        auth = {"Authorization": "Bearer cmd-token"}
        r = requests.post(url + "/api/v1/victims/7/review", json={"action": "bless"}, headers=auth, timeout=5)
        assert r.status_code == 400
        r = requests.post(url + "/api/v1/victims/7/review", json=body, headers=auth, timeout=5)
        assert r.status_code == 200 and r.json() == {"ok": True, "message": "victim 7 confirmed"}
        assert fake.reviews == [(7, 1, "seen", "incident-commander")]
        gpx = requests.get(url + "/api/v1/export/mission.gpx", timeout=5)
        assert gpx.status_code == 200 and b"victim 7" in gpx.content
        with requests.get(url + "/api/v1/events", stream=True, timeout=5) as ev:
            first = next(ev.iter_lines(decode_unicode=True))
            assert first == "event: status"
    finally:
        server.stop()
        store.close()


def test_tls_when_a_certificate_is_configured(tmp_path):
    """With tls_cert and tls_key the server speaks HTTPS only; a wearable that trusts the certificate is served."""
    cert, key = str(tmp_path / "cert.pem"), str(tmp_path / "key.pem")
    r = subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1", "-subj",
                        "/CN=127.0.0.1", "-addext", "subjectAltName=IP:127.0.0.1", "-keyout", key, "-out", cert],
                       capture_output=True, timeout=60)
    assert r.returncode == 0, r.stderr
    p = Post(tmp_path, tls_cert=cert, tls_key=key)
    try:
        assert p.url.startswith("https://")
        w = Wearable(WearableOptions(server=p.url, token="s3cret-1", device="vest-1", queue=str(tmp_path / "q.db"),
                                     verify=cert, backoff_min=0.05, backoff_max=0.1), log=lambda s: None)
        w.enqueue(gpx_document("responder1", walk(2)))
        assert w.flush(deadline=time.time() + 10)
        assert len(p.store.track("responder1")) == 2
        with pytest.raises(requests.RequestException):  # plain HTTP to the TLS port
            requests.post(p.url.replace("https://", "http://") + "/api/v1/batches", data=b"x", timeout=5)
        with pytest.raises(requests.exceptions.SSLError):  # a client that does not trust the certificate
            requests.get(p.url + "/api/v1/health", timeout=5)
    finally:
        p.close()
