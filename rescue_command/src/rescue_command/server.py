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

Accepted data is committed to the mission store before the answer is sent and handed to on_commit (the ROS bridge)
after the commit. Track points are converted to the map frame; points implying more than max_speed from the
agent's previous point, points without a time and points outside the mission area are dropped and counted; a
waypoint outside the mission area refuses the batch (a report placed kilometres away is a mistake to correct, not a
fix to drop).
"""
import asyncio
import dataclasses
import logging
import math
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


def make_app(ingest: Ingest, devices, options: ServerOptions):
    buckets = {}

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

    app = web.Application(client_max_size=options.max_body_bytes)
    app.router.add_post("/api/v1/batches", post_batch)
    app.router.add_get("/api/v1/health", health)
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
            self.runner = web.AppRunner(self.app, access_log=None)
            self.loop.run_until_complete(self.runner.setup())
            site = web.TCPSite(self.runner, self.o.host, self.o.port, ssl_context=ssl_context(self.o))
            self.loop.run_until_complete(site.start())
            self.port = site._server.sockets[0].getsockname()[1]
        except Exception as e:
            self._error = e
            self._ready.set()
            return
        self._ready.set()
        self.loop.run_forever()
        self.loop.run_until_complete(self.runner.cleanup())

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
