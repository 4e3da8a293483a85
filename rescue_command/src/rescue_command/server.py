"""The command post's ingest server for the responders' wearables (aiohttp).

    POST /api/v1/batches     one GPX 1.1 document (Content-Type application/gpx+xml)
        Authorization: Bearer <the device's token>      (config: devices file; none or wrong: 401)
        X-Batch-Id: <client-chosen id, 1..128 of [A-Za-z0-9._:-]>   (a retry with the same id is stored once)
      201  {"batch_id", "agent", "accepted": {track_points, waypoints, rfid_observations}, "dropped": {...}}
      200  the same answer again, "duplicate": true, for a retried batch
      400  no or malformed batch id          401  no or wrong token           409  batch id reused with another body
      413  body over max_body_bytes          415  not a GPX content type      422  invalid GPX, each problem with line
      429  over the device's rate (Retry-After)                               503  store full or failing (Retry-After)
    GET /api/v1/health        200 {"ok": true, "store": counts}  (no token)

The status page for the command post (web/: index.html and its script, nothing fetched from elsewhere), when a
status source is given (the ROS bridge; StatusSource below says what it provides):
    GET /                                  the page
    GET /api/v1/status                     the mission as JSON: map, team, tracks, tags, victims, reports
    GET /api/v1/events                     server-sent events: "status" with the JSON whenever it changes
    GET /api/v1/map.png                    the station's global grid
    GET /api/v1/victims/<id>/<n>/<color|thermal>.png   a victim's crops
    GET /api/v1/export/mission.gpx | mission.geojson   the mission exported (rescue_command/export.py)
    POST /api/v1/victims/<id>/review       {"action": "confirm" | "discard", "note"}; a commander's token (401
                                           without); 200 when the registry has stored it, 502 with its reason if not
Reading is open to whoever reaches the server (it listens on loopback unless configured otherwise); reviewing is not.

Accepted data is committed to the mission store before the answer is sent and handed to on_commit (the ROS bridge)
after the commit. Track points are converted to the map frame; points implying more than max_speed from the
agent's previous point, points without a time and points outside the mission area are dropped and counted; a
waypoint outside the mission area refuses the batch (a report placed kilometres away is a mistake to correct, not a
fix to drop).
"""
import asyncio
import dataclasses
import json
import logging
import math
import os
import re
import ssl
import threading
import time

from aiohttp import web

from . import protocol
from .geo import MapFrame
from .store import BatchConflict, MissionStore, StoreFull

log = logging.getLogger("rescue_command.server")
BATCH_ID = re.compile(r"^[A-Za-z0-9._:-]{1,128}$")
WEB_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "web"))
STATIC_FILES = {"index.html": "text/html", "app.js": "application/javascript", "style.css": "text/css"}
GPX_TYPES = ("application/gpx+xml", "application/xml", "text/xml")


@dataclasses.dataclass
class ServerOptions:
    host: str = "127.0.0.1"  # loopback unless the command post's network is configured
    port: int = 8470
    max_body_bytes: int = 1 << 20  # B: a batch of a few minutes of fixes is a few kB
    rate_per_s: float = 2.0  # batches per second per device, sustained
    rate_burst: int = 20  # batches a device may send at once (a queue flushed after an outage)
    max_speed: float = 3.0  # m/s on foot: faster between two fixes is an outlier
    mission_radius: float = 5000.0  # m around the geo origin
    parse_timeout: float = 5.0  # s per document
    tls_cert: str = ""  # PEM; with tls_key, the server speaks HTTPS only
    tls_key: str = ""

    @staticmethod
    def from_dict(d):
        known = {f.name for f in dataclasses.fields(ServerOptions)}
        unknown = set(d) - known
        if unknown:
            raise ValueError("unknown server options: %s" % ", ".join(sorted(unknown)))
        return ServerOptions(**d)


def load_devices(entries):
    """[{device, token, agent}] -> {token: (device, agent)}; refuses duplicates and empty tokens."""
    out = {}
    for e in entries or []:
        for k in ("device", "token", "agent"):
            if not str(e.get(k, "")).strip():
                raise ValueError("device entry %r needs %s" % (e, k))
        if e["token"] in out:
            raise ValueError("token of device %s is used twice" % e["device"])
        out[str(e["token"])] = (str(e["device"]), str(e["agent"]))
    return out


def load_commanders(entries):
    """[{name, token}] -> {token: name}: who may confirm or discard victims from the status page."""
    out = {}
    for e in entries or []:
        if not str(e.get("token", "")).strip() or not str(e.get("name", "")).strip():
            raise ValueError("commander entry %r needs name and token" % e)
        out[str(e["token"])] = str(e["name"])
    return out


class StatusSource:
    """What the status page shows, provided by the ROS bridge (or a test). version grows whenever status() changes."""
    version = 0

    def status(self):
        """{"t", "map": {"resolution", "origin": [x, y], "width", "height"} or None, "agents": [{name, type, state,
        age, link}], "tracks": {agent: [[x, y], ...]}, "tags": [{uid, x, y}], "victims": [{id, x, y, state, agents,
        confidence, first_seen, detections, crops: [[has_color, has_thermal], ...]}], "reports": [{agent, kind, x, y,
        description, t}]}; positions in the map frame, m."""
        raise NotImplementedError

    def map_png(self):
        return None

    def crop(self, victim_id, index, kind):
        return None

    def review(self, victim_id, action, note, commander):
        """-> (ok, message); blocking."""
        raise NotImplementedError


class TokenBucket:
    def __init__(self, rate, burst):
        self.rate, self.burst = rate, burst
        self.level, self.t = float(burst), time.monotonic()

    def take(self):
        """(True, 0) or (False, seconds until a token)."""
        now = time.monotonic()
        self.level = min(self.burst, self.level + (now - self.t) * self.rate)
        self.t = now
        if self.level >= 1.0:
            self.level -= 1.0
            return True, 0.0
        return False, (1.0 - self.level) / self.rate


class Rejected(Exception):
    def __init__(self, status, message, problems=None, retry_after=None):
        super().__init__(message)
        self.status, self.message, self.problems, self.retry_after = status, message, problems or [], retry_after


class Ingest:
    """The server's logic without HTTP: a batch's bytes for an agent -> the stored answer (or Rejected)."""

    def __init__(self, store: MissionStore, frame: MapFrame, options: ServerOptions, on_commit=None):
        self.store, self.frame, self.o = store, frame, options
        self.on_commit = on_commit
        self._last = {}  # agent -> (t, x, y) of its last accepted fix, for the speed check
        self._lock = threading.Lock()
        self.stats = {"accepted_batches": 0, "duplicate_batches": 0, "rejected_batches": 0}

    def _previous_fix(self, agent):
        if agent not in self._last:
            p = self.store.last_track_point(agent)
            self._last[agent] = (p["t"], p["x"], p["y"]) if p else None
        return self._last[agent]

    def ingest(self, batch_id, device, agent, body):
        try:
            previous = self.store.previous_answer(batch_id, body)
        except BatchConflict as e:
            raise Rejected(409, str(e))
        if previous is not None:
            self.stats["duplicate_batches"] += 1
            return dict(previous, duplicate=True), False
        try:
            batch = protocol.parse_batch(body)
        except protocol.ProtocolError as e:
            self.stats["rejected_batches"] += 1
            raise Rejected(422, "invalid GPX batch", e.problems)
        waypoints, problems = [], []
        for w in batch.waypoints:
            x, y = self.frame.to_map(w.lat, w.lon)
            if math.hypot(x, y) > self.o.mission_radius:
                problems.append(protocol.Problem(w.line, "waypoint at %.6f, %.6f is %.0f m from the mission's origin "
                                                 "(mission area: %.0f m)" % (w.lat, w.lon, math.hypot(x, y),
                                                                             self.o.mission_radius)))
                continue
            waypoints.append(dict(t=w.t, lat=w.lat, lon=w.lon, ele=None if math.isnan(w.ele) else w.ele, x=x, y=y,
                                  name=w.name, report=w.report.to_dict() if w.report else None,
                                  extension_xml=w.extension_xml))
        if problems:
            self.stats["rejected_batches"] += 1
            raise Rejected(422, "invalid GPX batch", problems)
        with self._lock:  # one batch of an agent at a time: the speed check needs the previous accepted fix
            dropped = {"untimed": batch.untimed_points, "outside_area": 0, "too_fast": 0}
            points = []
            last = self._previous_fix(agent)
            for p in batch.track_points:
                if p.t is None:
                    continue
                x, y = self.frame.to_map(p.lat, p.lon)
                if math.hypot(x, y) > self.o.mission_radius:
                    dropped["outside_area"] += 1
                    continue
                if last is not None:
                    dt = abs(p.t - last[0])
                    d = math.hypot(x - last[1], y - last[2])
                    if d > self.o.max_speed * dt + 1e-9:
                        dropped["too_fast"] += 1
                        continue
                points.append((p.t, p.lat, p.lon, None if math.isnan(p.ele) else p.ele, x, y))
                last = (p.t, x, y)
            n_rfid = sum(len(r["ids"]) for w in waypoints for r in (w["report"] or {}).get("rfids", []))
            answer = {"batch_id": batch_id, "agent": agent,
                      "accepted": {"track_points": len(points), "waypoints": len(waypoints),
                                   "rfid_observations": n_rfid},
                      "dropped": dropped, "foreign_extensions": batch.foreign_extensions}
            try:
                answer, duplicate = self.store.store_batch(batch_id, device, agent, body, points, waypoints, answer)
            except StoreFull as e:
                raise Rejected(503, "the mission store is full (%s); nothing of this batch was stored" % e,
                               retry_after=30)
            except BatchConflict as e:
                raise Rejected(409, str(e))
            if duplicate:
                self.stats["duplicate_batches"] += 1
                return dict(answer, duplicate=True), False
            self._last[agent] = last
        self.stats["accepted_batches"] += 1
        if self.on_commit:
            try:
                self.on_commit(agent, points, waypoints)
            except Exception:  # the batch is stored; a failing consumer must not turn it into an error
                log.exception("on_commit failed for batch %s", batch_id)
        return answer, True


def _json_error(status, message, problems=(), retry_after=None):
    body = {"error": message, "problems": [{"line": p.line, "reason": p.reason} for p in problems]}
    headers = {"Retry-After": str(int(math.ceil(retry_after)))} if retry_after else None
    if status == 401:
        headers = {"WWW-Authenticate": 'Bearer realm="rescue command post"'}
    return web.json_response(body, status=status, headers=headers)


def make_app(ingest: Ingest, devices, options: ServerOptions, status_source: StatusSource = None, commanders=None):
    buckets = {}
    commanders = commanders or {}

    async def post_batch(request):
        auth = request.headers.get("Authorization", "")
        token = auth[7:].strip() if auth.startswith("Bearer ") else ""
        if token not in devices:
            return _json_error(401, "a valid device token is required (Authorization: Bearer <token>)")
        device, agent = devices[token]
        ok, wait = buckets.setdefault(device, TokenBucket(options.rate_per_s, options.rate_burst)).take()
        if not ok:
            return _json_error(429, "device %s is over its rate of %.1f batches/s" % (device, options.rate_per_s),
                               retry_after=max(1.0, wait))
        batch_id = request.headers.get("X-Batch-Id", "")
        if not BATCH_ID.match(batch_id):
            return _json_error(400, "X-Batch-Id is missing or malformed (1..128 of A-Z a-z 0-9 . _ : -)")
        ctype = request.content_type
        if ctype not in GPX_TYPES:
            return _json_error(415, "Content-Type %s: expected application/gpx+xml" % ctype)
        if request.content_length is not None and request.content_length > options.max_body_bytes:
            return _json_error(413, "body of %d B over the limit of %d B"
                               % (request.content_length, options.max_body_bytes))
        try:
            body = await request.read()
        except web.HTTPRequestEntityTooLarge:
            return _json_error(413, "body over the limit of %d B" % options.max_body_bytes)
        loop = asyncio.get_running_loop()
        try:
            answer, new = await asyncio.wait_for(
                loop.run_in_executor(None, ingest.ingest, batch_id, device, agent, body), options.parse_timeout)
        except Rejected as e:
            log.info("batch %s from %s refused: %d %s %s", batch_id, device, e.status, e.message,
                     "; ".join(str(p) for p in e.problems[:3]))
            return _json_error(e.status, e.message, e.problems, e.retry_after)
        except asyncio.TimeoutError:
            return _json_error(503, "the batch took longer than %.0f s to process" % options.parse_timeout,
                               retry_after=5)
        except Exception as e:  # the store failing: nothing acknowledged, the client retries
            log.exception("batch %s from %s failed", batch_id, device)
            return _json_error(503, "the command post could not store the batch: %s" % e, retry_after=10)
        return web.json_response(answer, status=201 if new else 200)

    async def health(request):
        return web.json_response({"ok": True, "store": ingest.store.counts(), "stats": ingest.stats})

    async def page(request):
        name = request.match_info.get("name", "index.html")
        if name not in STATIC_FILES:
            raise web.HTTPNotFound()
        with open(os.path.join(WEB_DIR, name), "rb") as f:
            return web.Response(body=f.read(), content_type=STATIC_FILES[name],
                                headers={"Cache-Control": "no-cache"})

    async def status(request):
        return web.json_response(status_source.status())

    async def events(request):
        resp = web.StreamResponse(headers={"Content-Type": "text/event-stream", "Cache-Control": "no-cache"})
        await resp.prepare(request)
        seen, quiet = -1, 0.0
        try:
            while True:
                if status_source.version != seen:
                    seen = status_source.version
                    await resp.write(("event: status\ndata: %s\n\n" % json.dumps(status_source.status()))
                                     .encode())
                    quiet = 0.0
                elif quiet >= 10.0:  # a comment keeps proxies and the browser from timing the stream out
                    await resp.write(b": alive\n\n")
                    quiet = 0.0
                # Changes within half a second go out as one (a mission changes many times a second; a browser
                # redrawing each would load the command post's machine for nothing).
                await asyncio.sleep(0.5)
                quiet += 0.5
        except (ConnectionResetError, asyncio.CancelledError):
            pass
        return resp

    async def map_png(request):
        png = status_source.map_png()
        if png is None:
            raise web.HTTPNotFound(text="no map yet")
        return web.Response(body=png, content_type="image/png", headers={"Cache-Control": "no-cache"})

    async def crop(request):
        try:
            vid, n = int(request.match_info["id"]), int(request.match_info["n"])
        except ValueError:
            raise web.HTTPBadRequest()
        kind = request.match_info["kind"]
        png = status_source.crop(vid, n, kind) if kind in ("color", "thermal") else None
        if png is None:
            raise web.HTTPNotFound()
        return web.Response(body=png, content_type="image/png")

    async def review(request):
        auth = request.headers.get("Authorization", "")
        token = auth[7:].strip() if auth.startswith("Bearer ") else ""
        if token not in commanders:
            return _json_error(401, "reviewing a victim needs a commander's token (Authorization: Bearer <token>)")
        try:
            vid = int(request.match_info["id"])
            body = await request.json()
            action = {"confirm": 1, "discard": 2}[body.get("action")]
            note = str(body.get("note", ""))[:500]
        except (ValueError, KeyError, TypeError, AttributeError):
            return _json_error(400, 'expected {"action": "confirm" | "discard", "note": "..."}')
        loop = asyncio.get_running_loop()
        ok, message = await loop.run_in_executor(None, status_source.review, vid, action, note, commanders[token])
        log.info("review of victim %d by %s: %s", vid, commanders[token], message)
        return web.json_response({"ok": ok, "message": message}, status=200 if ok else 502)

    async def exported(request):
        from . import export
        name = request.match_info["name"]
        if name == "mission.gpx":
            return web.Response(body=export.gpx(status_source.status(), ingest.frame), content_type="application/gpx+xml",
                                headers={"Content-Disposition": "attachment; filename=mission.gpx"})
        if name == "mission.geojson":
            return web.Response(body=export.geojson(status_source.status(), ingest.frame),
                                content_type="application/geo+json")
        raise web.HTTPNotFound()

    app = web.Application(client_max_size=options.max_body_bytes)
    app.router.add_post("/api/v1/batches", post_batch)
    app.router.add_get("/api/v1/health", health)
    if status_source is not None:
        app.router.add_get("/", page)
        app.router.add_get("/static/{name}", page)
        app.router.add_get("/api/v1/status", status)
        app.router.add_get("/api/v1/events", events)
        app.router.add_get("/api/v1/map.png", map_png)
        app.router.add_get("/api/v1/victims/{id}/{n}/{kind}.png", crop)
        app.router.add_post("/api/v1/victims/{id}/review", review)
        app.router.add_get("/api/v1/export/{name}", exported)
    return app


def ssl_context(options: ServerOptions):
    if not options.tls_cert and not options.tls_key:
        return None
    if not (options.tls_cert and options.tls_key):
        raise ValueError("TLS needs both tls_cert and tls_key")
    ctx = ssl.create_default_context(ssl.Purpose.CLIENT_AUTH)
    ctx.load_cert_chain(options.tls_cert, options.tls_key)
    return ctx


class ServerThread:
    """The app on its own event loop in a thread (for the ROS node and the tests); start() returns once listening."""

    def __init__(self, app, options: ServerOptions):
        self.app, self.o = app, options
        self.loop = asyncio.new_event_loop()
        self._ready = threading.Event()
        self._error = None
        self.port = None
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        asyncio.set_event_loop(self.loop)
        try:
            # lingering_time: after a refused oversized body, drain at most 1 s of it (aiohttp: 10 s) before closing
            self.runner = web.AppRunner(self.app, access_log=None, lingering_time=1.0)
            self.loop.run_until_complete(self.runner.setup())
            # shutdown_timeout: the status page's event streams never end by themselves
            site = web.TCPSite(self.runner, self.o.host, self.o.port, ssl_context=ssl_context(self.o),
                               shutdown_timeout=1.0)
            self.loop.run_until_complete(site.start())
            self.port = site._server.sockets[0].getsockname()[1]
        except Exception as e:
            self._error = e
            self._ready.set()
            return
        self._ready.set()
        self.loop.run_forever()
        self.loop.run_until_complete(self.runner.cleanup())
        pending = asyncio.all_tasks(self.loop)  # event streams of pages still open
        for t in pending:
            t.cancel()
        self.loop.run_until_complete(asyncio.gather(*pending, return_exceptions=True))
        self.loop.close()

    def start(self, timeout=10.0):
        self._thread.start()
        self._ready.wait(timeout)
        if self._error:
            raise self._error
        return self

    def stop(self):
        if self.loop.is_running():
            self.loop.call_soon_threadsafe(self.loop.stop)
        self._thread.join(5.0)

    def url(self):
        return "%s://%s:%d" % ("https" if self.o.tls_cert else "http", self.o.host, self.port)
