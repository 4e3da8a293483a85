"""The two durable ends of the team link, ROS-free: the sender's outbox and the receiver's inbox (SQLite, WAL).

The broker (Mosquitto) only carries messages; what survives a crash of the robot, the command post or the broker is
what these two files hold. A message leaves the sender's outbox only when the receiver acknowledges it end to end,
after it holds it on its own disk (applied, or parked until the messages before it arrive); until then it is sent
again every `resend_after` seconds and after every reconnection. The receiver applies each message once: messages
carry (sender, epoch, stream, seq), where the epoch is drawn when an outbox file is created (a robot whose outbox was
wiped starts a new epoch, not a replay of old numbers) and seq counts per stream from 1.

Two delivery modes per stream:
- ``reliable``: every message, in order (RFID edges: the station's chains need them in sequence); one that arrives
  early is parked until the gap is filled.
- ``latest``: only the newest matters (a pose, a status); an unsent older one in the outbox is replaced by the newer,
  and the receiver drops anything older than what it applied.
"""
import os
import sqlite3
import threading
import uuid

RELIABLE, LATEST = "reliable", "latest"
MODES = (RELIABLE, LATEST)


def _connect(path):
    if path != ":memory:":
        d = os.path.dirname(os.path.abspath(path))
        os.makedirs(d, exist_ok=True)
    db = sqlite3.connect(path, check_same_thread=False, isolation_level=None)
    db.execute("PRAGMA journal_mode=WAL")
    db.execute("PRAGMA synchronous=FULL")  # what is acknowledged is on disk
    return db


def _add_column(db, table, column):
    """A file written by an older version lacks the column: added (NULL in the old rows)."""
    if column.split()[0] not in [r[1] for r in db.execute("PRAGMA table_info(%s)" % table)]:
        db.execute("ALTER TABLE %s ADD COLUMN %s" % (table, column))


# The columns of an outbox row as the senders' queries return them.
_ROW = "id, dest, stream, seq, mode, type, payload, created, mission"


class Outbox:
    """Messages not yet acknowledged by their receiver, in order, on disk."""

    def __init__(self, path):
        self._lock = threading.Lock()
        self._db = _connect(path)
        with self._lock:
            self._db.executescript("""
                CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT);
                CREATE TABLE IF NOT EXISTS streams(dest TEXT, stream TEXT, last_seq INTEGER,
                                                   PRIMARY KEY(dest, stream));
                CREATE TABLE IF NOT EXISTS outbox(id INTEGER PRIMARY KEY AUTOINCREMENT, dest TEXT, stream TEXT,
                                                  seq INTEGER, mode TEXT, type TEXT, payload BLOB, created REAL,
                                                  sent REAL, attempts INTEGER DEFAULT 0, mission REAL);
                CREATE INDEX IF NOT EXISTS outbox_stream ON outbox(dest, stream, seq);
            """)
            _add_column(self._db, "outbox", "mission REAL")
            row = self._db.execute("SELECT value FROM meta WHERE key='epoch'").fetchone()
            if row is None:
                self.epoch = uuid.uuid4().hex[:12]
                self._db.execute("INSERT INTO meta VALUES('epoch', ?)", (self.epoch,))
            else:
                self.epoch = row[0]

    def put(self, dest, stream, payload, mode=RELIABLE, type_name="", now=0.0, mission=None):
        """Stores a message for dest, produced at `now` (wall clock) and `mission` (mission time, for the delivery
        figures); returns its seq (committed when this returns)."""
        if mode not in MODES:
            raise ValueError("mode %r is not one of %s" % (mode, MODES))
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            try:
                row = self._db.execute("SELECT last_seq FROM streams WHERE dest=? AND stream=?",
                                       (dest, stream)).fetchone()
                seq = (row[0] if row else 0) + 1
                self._db.execute("INSERT OR REPLACE INTO streams VALUES(?, ?, ?)", (dest, stream, seq))
                if mode == LATEST:  # superseded: the receiver would drop it anyway
                    self._db.execute("DELETE FROM outbox WHERE dest=? AND stream=?", (dest, stream))
                self._db.execute("INSERT INTO outbox(dest, stream, seq, mode, type, payload, created, mission) "
                                 "VALUES(?, ?, ?, ?, ?, ?, ?, ?)",
                                 (dest, stream, seq, mode, type_name, sqlite3.Binary(payload), now, mission))
                self._db.execute("COMMIT")
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
        return seq

    def due(self, now, resend_after, limit=100):
        """Messages to send now: never sent, or sent more than resend_after s ago and not acknowledged. Oldest
        first: [(id, dest, stream, seq, mode, type, payload, created, mission)]."""
        with self._lock:
            return self._db.execute(
                "SELECT " + _ROW + " FROM outbox "
                "WHERE sent IS NULL OR sent < ? ORDER BY id LIMIT ?", (now - resend_after, limit)).fetchall()

    def unsent(self, dest, limit):
        """Messages for dest never sent, oldest first (same rows as due())."""
        with self._lock:
            return self._db.execute(
                "SELECT " + _ROW + " FROM outbox WHERE dest=? AND sent IS NULL "
                "ORDER BY id LIMIT ?", (dest, limit)).fetchall()

    def overdue(self, dest, now, resend_after, limit, sent_before=None):
        """Messages for dest sent more than resend_after s ago (and before sent_before, when given) and not
        acknowledged, oldest first."""
        cutoff = now - resend_after if sent_before is None else min(now - resend_after, sent_before)
        with self._lock:
            return self._db.execute(
                "SELECT " + _ROW + " FROM outbox WHERE dest=? AND sent < ? "
                "ORDER BY id LIMIT ?", (dest, cutoff, limit)).fetchall()

    def in_flight(self, dest):
        """Messages for dest sent and not yet acknowledged."""
        with self._lock:
            return self._db.execute("SELECT COUNT(*) FROM outbox WHERE dest=? AND sent IS NOT NULL",
                                    (dest,)).fetchone()[0]

    def destinations(self):
        with self._lock:
            return [r[0] for r in self._db.execute("SELECT DISTINCT dest FROM outbox")]

    def mark_sent(self, ids, now):
        with self._lock:
            self._db.executemany("UPDATE outbox SET sent=?, attempts=attempts+1 WHERE id=?", [(now, i) for i in ids])

    def resend_all(self):
        """After a reconnection: everything unacknowledged goes out again (the broker may have lost it)."""
        with self._lock:
            self._db.execute("UPDATE outbox SET sent=NULL")

    def ack(self, dest, stream, seq):
        """The receiver holds (dest, stream, seq): gone from the outbox. Returns (rows gone, when the message was last
        sent or None)."""
        with self._lock:
            row = self._db.execute("SELECT MAX(sent) FROM outbox WHERE dest=? AND stream=? AND seq=?",
                                   (dest, stream, seq)).fetchone()
            c = self._db.execute("DELETE FROM outbox WHERE dest=? AND stream=? AND seq=?", (dest, stream, seq))
            return c.rowcount, row[0] if row else None

    def depth(self):
        with self._lock:
            return self._db.execute("SELECT COUNT(*) FROM outbox").fetchone()[0]

    def oldest_age(self, now):
        """s since the oldest unacknowledged message was produced (0 when empty)."""
        with self._lock:
            row = self._db.execute("SELECT MIN(created) FROM outbox").fetchone()
        return 0.0 if row[0] is None else max(0.0, now - row[0])

    def close(self):
        with self._lock:
            self._db.close()


class Inbox:
    """What a receiver applied, per (sender, epoch, stream), and the reliable messages parked until their turn."""

    def __init__(self, path):
        self._lock = threading.Lock()
        self._db = _connect(path)
        with self._lock:
            self._db.executescript("""
                CREATE TABLE IF NOT EXISTS applied(sender TEXT, epoch TEXT, stream TEXT, last_seq INTEGER,
                                                   PRIMARY KEY(sender, epoch, stream));
                CREATE TABLE IF NOT EXISTS parked(sender TEXT, epoch TEXT, stream TEXT, seq INTEGER, type TEXT,
                                                  payload BLOB, created REAL, mission REAL,
                                                  PRIMARY KEY(sender, epoch, stream, seq));
            """)
            _add_column(self._db, "parked", "mission REAL")

    def _last(self, sender, epoch, stream):
        row = self._db.execute("SELECT last_seq FROM applied WHERE sender=? AND epoch=? AND stream=?",
                               (sender, epoch, stream)).fetchone()
        return row[0] if row else 0

    def offer(self, sender, epoch, stream, seq, mode, type_name, payload, created, mission=None):
        """A message arrived. Returns (ready, duplicate): ready = [(seq, type, payload, created, mission)] to apply now, in
        order (each followed by applied()); duplicate = it was applied or parked before. A message that comes early
        is parked on disk (ready empty). The caller acknowledges the message in every case once this returns."""
        with self._lock:
            last = self._last(sender, epoch, stream)
            # A parked message whose turn came but whose application failed (the caller then withholds this
            # arrival's acknowledgement, so it comes again) was acknowledged when it was parked: its sender will not
            # send it again. Every later arrival of the stream takes such a stranded run up again.
            if seq <= last:
                return self._run(sender, epoch, stream, last + 1), True
            if mode == LATEST:
                return [(seq, type_name, payload, created, mission)], False
            if seq > last + 1:
                c = self._db.execute("INSERT OR IGNORE INTO parked(sender, epoch, stream, seq, type, payload, created, "
                                     "mission) VALUES(?, ?, ?, ?, ?, ?, ?, ?)",
                                     (sender, epoch, stream, seq, type_name, sqlite3.Binary(payload), created, mission))
                return self._run(sender, epoch, stream, last + 1), c.rowcount == 0
            return [(seq, type_name, payload, created, mission)] + self._run(sender, epoch, stream, seq + 1), False

    def _run(self, sender, epoch, stream, first):
        """The parked messages first, first + 1, ... up to the first gap."""
        rows = self._db.execute("SELECT seq, type, payload, created, mission FROM parked WHERE sender=? AND epoch=? AND "
                                "stream=? AND seq>=? ORDER BY seq", (sender, epoch, stream, first)).fetchall()
        run = []
        for r in rows:
            if r[0] != first + len(run):
                break
            run.append((r[0], r[1], bytes(r[2]), r[3], r[4]))
        return run

    def applied(self, sender, epoch, stream, seq):
        """seq of that stream has been applied (after the effect, so that a crash in between repeats rather than
        loses it; the consumers of reliable streams are idempotent on their own keys)."""
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            self._db.execute("INSERT INTO applied VALUES(?, ?, ?, ?) ON CONFLICT(sender, epoch, stream) "
                             "DO UPDATE SET last_seq=MAX(last_seq, excluded.last_seq)", (sender, epoch, stream, seq))
            self._db.execute("DELETE FROM parked WHERE sender=? AND epoch=? AND stream=? AND seq<=?",
                             (sender, epoch, stream, seq))
            self._db.execute("COMMIT")

    def parked(self):
        with self._lock:
            return self._db.execute("SELECT COUNT(*) FROM parked").fetchone()[0]

    def close(self):
        with self._lock:
            self._db.close()
