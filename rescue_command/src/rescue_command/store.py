"""The command post's durable mission store (SQLite, WAL journal): what the responders' wearables delivered (batches,
track points, waypoints with their rescue reports, the RFID observations in them), one transaction per batch.

Nothing is acknowledged to a client before its batch's transaction has committed (synchronous=FULL in WAL mode: a
commit survives a power cut). A batch id is stored with the SHA-256 of its body: the same id again is a retry and
gets the first answer back (stored once); the same id with another body is a conflict.

The file is the whole mission store: the RFID-SLAM station (rescue_slam/station_store.h) and the victim registry
(rescue_victim/registry.h) keep their tables in it too. Each component's schema version is its row of
schema_versions; this one's ("command_post") migrations are applied in order on open, and a database whose version
is newer than this code is refused rather than written.
"""
import hashlib
import json
import sqlite3
import threading
import time

MIGRATIONS = [
    # 1: the wearables' deliveries.
    """
    CREATE TABLE agents (name TEXT PRIMARY KEY, kind TEXT NOT NULL, team TEXT, first_seen REAL, last_seen REAL);
    CREATE TABLE batches (batch_id TEXT PRIMARY KEY, device TEXT NOT NULL, agent TEXT NOT NULL,
                          received REAL NOT NULL, body_sha256 TEXT NOT NULL, answer TEXT NOT NULL);
    CREATE TABLE track_points (id INTEGER PRIMARY KEY, agent TEXT NOT NULL, batch_id TEXT NOT NULL
                               REFERENCES batches(batch_id), t REAL, lat REAL NOT NULL, lon REAL NOT NULL, ele REAL,
                               x REAL NOT NULL, y REAL NOT NULL);
    CREATE INDEX track_points_agent_t ON track_points(agent, t);
    CREATE TABLE waypoints (id INTEGER PRIMARY KEY, agent TEXT NOT NULL, batch_id TEXT NOT NULL
                            REFERENCES batches(batch_id), t REAL, lat REAL NOT NULL, lon REAL NOT NULL, ele REAL,
                            x REAL NOT NULL, y REAL NOT NULL, name TEXT, report TEXT, extension_xml TEXT);
    CREATE INDEX waypoints_agent_t ON waypoints(agent, t);
    CREATE TABLE rfid_observations (id INTEGER PRIMARY KEY, waypoint_id INTEGER NOT NULL REFERENCES waypoints(id),
                                    agent TEXT NOT NULL, tag_id TEXT NOT NULL, t REAL, x REAL NOT NULL,
                                    y REAL NOT NULL, proximity INTEGER, bearing INTEGER, height INTEGER);
    CREATE INDEX rfid_observations_agent_t ON rfid_observations(agent, t);
    """,
]
SCHEMA_VERSION = len(MIGRATIONS)


class BatchConflict(Exception):
    """A batch id seen before with another body."""


class StoreFull(Exception):
    """The disk (or the database's page limit) is full: nothing of this write was stored."""


class MissionStore:
    def __init__(self, path, max_page_count=None):
        # One connection shared by the server's threads under a lock: SQLite serialises writers anyway, and one
        # connection keeps every acknowledged write visible to every reader at once.
        self.path = path
        self._lock = threading.Lock()
        # timeout: the station and the registry write the same file; a writer waits for the other's transaction
        self._db = sqlite3.connect(path, check_same_thread=False, isolation_level=None, timeout=10.0)
        self._db.row_factory = sqlite3.Row
        if path != ":memory:":
            mode = self._db.execute("PRAGMA journal_mode=WAL").fetchone()[0]
            if mode.lower() != "wal":
                raise RuntimeError("%s: SQLite refused WAL mode (journal_mode=%s)" % (path, mode))
        self._db.execute("PRAGMA synchronous=FULL")
        self._db.execute("PRAGMA foreign_keys=ON")
        if max_page_count:  # for tests of a full disk: SQLite answers SQLITE_FULL past this many pages
            self._db.execute("PRAGMA max_page_count=%d" % int(max_page_count))
        self._migrate()

    def close(self):
        with self._lock:
            self._db.close()

    COMPONENT = "command_post"

    def version(self):
        row = self._db.execute("SELECT version FROM schema_versions WHERE component=?", (self.COMPONENT,)).fetchone()
        return row[0] if row else 0

    def _migrate(self):
        self._db.execute("CREATE TABLE IF NOT EXISTS schema_versions (component TEXT PRIMARY KEY, "
                         "version INTEGER NOT NULL)")
        v = self.version()
        if v > SCHEMA_VERSION:
            raise RuntimeError("%s: schema version %d is newer than this code's %d; refusing to write it"
                               % (self.path, v, SCHEMA_VERSION))
        for n in range(v, SCHEMA_VERSION):
            with self._lock:
                self._db.execute("BEGIN IMMEDIATE")
                try:
                    # statement by statement: executescript() would commit on its own, outside this transaction
                    for statement in MIGRATIONS[n].split(";"):
                        if statement.strip():
                            self._db.execute(statement)
                    self._db.execute("INSERT OR REPLACE INTO schema_versions VALUES (?, ?)", (self.COMPONENT, n + 1))
                    self._db.execute("COMMIT")
                except Exception:
                    self._db.execute("ROLLBACK")
                    raise

    # --- batches -----------------------------------------------------------------------------------------------
    @staticmethod
    def digest(body):
        return hashlib.sha256(body).hexdigest()

    def previous_answer(self, batch_id, body):
        """The answer given to this batch before (a retry), None if it is new; BatchConflict for another body."""
        with self._lock:
            row = self._db.execute("SELECT body_sha256, answer FROM batches WHERE batch_id=?", (batch_id,)).fetchone()
        if row is None:
            return None
        if row["body_sha256"] != self.digest(body):
            raise BatchConflict("batch %s was stored before with another body" % batch_id)
        return json.loads(row["answer"])

    def store_batch(self, batch_id, device, agent, body, track_points, waypoints, answer, kind="responder"):
        """One transaction: the batch, its points ((t, lat, lon, ele, x, y)), its waypoints (dicts: t, lat, lon, ele,
        x, y, name, report (dict or None), extension_xml). Returns (answer, duplicate): a retry returns the first
        answer and stores nothing."""
        now = time.time()
        with self._lock:
            try:
                self._db.execute("BEGIN IMMEDIATE")
                row = self._db.execute("SELECT body_sha256, answer FROM batches WHERE batch_id=?",
                                       (batch_id,)).fetchone()
                if row is not None:
                    self._db.execute("ROLLBACK")
                    if row["body_sha256"] != self.digest(body):
                        raise BatchConflict("batch %s was stored before with another body" % batch_id)
                    return json.loads(row["answer"]), True
                self._db.execute("INSERT INTO batches VALUES (?, ?, ?, ?, ?, ?)",
                                 (batch_id, device, agent, now, self.digest(body), json.dumps(answer)))
                self._db.execute("INSERT INTO agents (name, kind, first_seen, last_seen) VALUES (?, ?, ?, ?) "
                                 "ON CONFLICT(name) DO UPDATE SET last_seen=excluded.last_seen", (agent, kind, now, now))
                self._db.executemany(
                    "INSERT INTO track_points (agent, batch_id, t, lat, lon, ele, x, y) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                    [(agent, batch_id) + tuple(p) for p in track_points])
                for w in waypoints:
                    report = w.get("report")
                    cur = self._db.execute(
                        "INSERT INTO waypoints (agent, batch_id, t, lat, lon, ele, x, y, name, report, extension_xml) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                        (agent, batch_id, w["t"], w["lat"], w["lon"], w["ele"], w["x"], w["y"], w.get("name", ""),
                         json.dumps(report) if report is not None else None, w.get("extension_xml", "")))
                    w["id"] = cur.lastrowid  # for the consumers after the commit (report ids on ROS)
                    for r in (report or {}).get("rfids", []):
                        for tag in r["ids"]:
                            self._db.execute(
                                "INSERT INTO rfid_observations (waypoint_id, agent, tag_id, t, x, y, proximity, "
                                "bearing, height) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                                (cur.lastrowid, agent, tag, w["t"], w["x"], w["y"], r.get("proximity"),
                                 r.get("bearing"), r.get("height")))
                self._db.execute("COMMIT")
                return answer, False
            except sqlite3.OperationalError as e:
                if self._db.in_transaction:
                    self._db.execute("ROLLBACK")
                if "full" in str(e).lower():
                    raise StoreFull(str(e))
                raise
            except BaseException:
                if self._db.in_transaction:
                    self._db.execute("ROLLBACK")
                raise

    # --- reading ------------------------------------------------------------------------------------------------
    def _all(self, sql, args=()):
        with self._lock:
            return [dict(r) for r in self._db.execute(sql, args).fetchall()]

    def batch_ids(self):
        return [r["batch_id"] for r in self._all("SELECT batch_id FROM batches ORDER BY received")]

    def counts(self):
        out = {}
        for table in ("batches", "track_points", "waypoints", "rfid_observations", "agents"):
            out[table] = self._all("SELECT COUNT(*) AS n FROM %s" % table)[0]["n"]
        return out

    def agents(self):
        return self._all("SELECT * FROM agents ORDER BY name")

    def track(self, agent):
        return self._all("SELECT t, lat, lon, ele, x, y FROM track_points WHERE agent=? ORDER BY t, id", (agent,))

    def waypoints(self, agent=None):
        rows = self._all("SELECT * FROM waypoints" + (" WHERE agent=?" if agent else "") + " ORDER BY t, id",
                         (agent,) if agent else ())
        for r in rows:
            r["report"] = json.loads(r["report"]) if r["report"] else None
        return rows

    def rfid_observations(self, agent=None):
        return self._all("SELECT * FROM rfid_observations" + (" WHERE agent=?" if agent else "") + " ORDER BY t, id",
                         (agent,) if agent else ())

    def victim_crops(self, victim_id):
        """[(has_color, has_thermal)] of the victim registry's detections of this victim, in their order (the
        registry's tables; empty when it has not written any)."""
        try:
            rows = self._all("SELECT color IS NOT NULL AS c, thermal IS NOT NULL AS t FROM detections "
                             "WHERE victim_id=? ORDER BY rowid", (victim_id,))
        except sqlite3.OperationalError:  # no registry tables in this store
            return []
        return [(bool(r["c"]), bool(r["t"])) for r in rows]

    def victim_crop(self, victim_id, index, kind):
        """PNG bytes of one crop ("color" or "thermal") of the victim's index-th detection, None if there is none."""
        if kind not in ("color", "thermal"):
            raise ValueError(kind)
        try:
            rows = self._all("SELECT %s AS png FROM detections WHERE victim_id=? ORDER BY rowid LIMIT 1 OFFSET ?"
                             % kind, (victim_id, index))
        except sqlite3.OperationalError:
            return None
        return bytes(rows[0]["png"]) if rows and rows[0]["png"] is not None else None

    def victim_reviews(self, victim_id):
        try:
            return self._all("SELECT state, note, t FROM victim_reviews WHERE victim_id=? ORDER BY rowid", (victim_id,))
        except sqlite3.OperationalError:
            return []

    def last_track_point(self, agent):
        rows = self._all("SELECT t, x, y FROM track_points WHERE agent=? AND t IS NOT NULL ORDER BY t DESC, id DESC "
                         "LIMIT 1", (agent,))
        return rows[0] if rows else None
