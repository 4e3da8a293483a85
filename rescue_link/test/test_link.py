"""The team link against a real Mosquitto broker on loopback (started by the fixture on a free port): delivery in order
and once, the broker killed with -9 mid-stream and restarted, a receiver that is away and comes back, a sender
restarted on its outbox, `latest` streams, a payload over the limit, an apply that fails, presence, a peer's clock
that is seconds off."""
import os
import threading
import time

import pytest

from mosquitto_broker import MOSQUITTO, Broker  # beside this file
from rescue_link.link import LinkOptions, TeamLink
from rescue_link.queues import LATEST, Inbox, Outbox

pytestmark = pytest.mark.skipif(not os.path.exists(MOSQUITTO), reason="mosquitto is not installed (make setup)")


@pytest.fixture
def broker(tmp_path):
    b = Broker(str(tmp_path / "broker"))
    yield b
    b.stop()


class Receiver:
    def __init__(self, fail_once=()):
        self.got, self.lock = [], threading.Lock()
        self.fail_once = set(fail_once)

    def __call__(self, sender, stream, type_name, payload, created):
        seq = int(payload.decode())
        if seq in self.fail_once:
            self.fail_once.discard(seq)
            raise RuntimeError("not now")
        with self.lock:
            self.got.append((sender, stream, seq))

    def seqs(self, stream="s"):
        with self.lock:
            return [q for _, s, q in self.got if s == stream]


def link(broker, tmp_path, name, apply, mission_clock=None, **kw):
    o = LinkOptions(name, port=broker.port, resend_after=kw.pop("resend_after", 0.5), keepalive=1.0,
                    reconnect_min=0.1, reconnect_max=0.5, **kw)
    t = TeamLink(o, str(tmp_path / (name + "_out.db")), str(tmp_path / (name + "_in.db")), apply, log=lambda m: None,
                 mission_clock=mission_clock)
    t.start()
    return t


def wait(cond, timeout=20.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if cond():
            return True
        time.sleep(0.02)
    return cond()


def test_delivered_once_in_order_and_acknowledged(broker, tmp_path):
    rx = Receiver()
    b = link(broker, tmp_path, "station", rx)
    a = link(broker, tmp_path, "zerg1", Receiver())
    try:
        for i in range(1, 201):
            a.send("station", "s", str(i).encode())
        assert wait(lambda: len(rx.seqs()) == 200)
        assert rx.seqs() == list(range(1, 201))
        assert wait(lambda: a.queue_depth() == 0), "acknowledged messages stay in the outbox"
        assert all(g[0] == "zerg1" for g in rx.got)
    finally:
        a.stop()
        b.stop()


def test_broker_killed_mid_stream_loses_and_repeats_nothing(broker, tmp_path):
    rx = Receiver()
    b = link(broker, tmp_path, "station", rx)
    a = link(broker, tmp_path, "zerg1", Receiver())
    try:
        def produce():
            for i in range(1, 301):
                a.send("station", "s", str(i).encode())
                time.sleep(0.002)
        t = threading.Thread(target=produce)
        t.start()
        assert wait(lambda: len(rx.seqs()) >= 80)
        broker.kill()  # what it held in memory is gone
        time.sleep(1.0)
        broker.start()
        t.join()
        assert wait(lambda: len(rx.seqs()) >= 300, 30.0), "%d of 300 applied" % len(rx.seqs())
        time.sleep(1.0)  # resends still in flight must not apply again
        assert rx.seqs() == list(range(1, 301))
        assert wait(lambda: a.queue_depth() == 0)
        assert a.stats.disconnects >= 1 and b.stats.disconnects >= 1
    finally:
        a.stop()
        b.stop()


def test_a_receiver_away_gets_everything_when_back(broker, tmp_path):
    rx = Receiver()
    a = link(broker, tmp_path, "zerg1", Receiver())
    try:
        assert wait(lambda: a.connected)
        for i in range(1, 51):
            a.send("station", "s", str(i).encode())
        time.sleep(0.5)
        assert a.queue_depth() == 50, "unacknowledged: still in the outbox"
        assert a.oldest_unsent_age() > 0.3
        b = link(broker, tmp_path, "station", rx)
        assert wait(lambda: len(rx.seqs()) == 50)
        assert rx.seqs() == list(range(1, 51))
        assert wait(lambda: a.queue_depth() == 0)
        b.stop()
        # Away again, and a restart of the station's bridge on its inbox: what it applied is not applied again.
        for i in range(51, 61):
            a.send("station", "s", str(i).encode())
        rx2 = Receiver()
        b = link(broker, tmp_path, "station", rx2)
        assert wait(lambda: len(rx2.seqs()) == 10)
        time.sleep(0.7)
        assert rx2.seqs() == list(range(51, 61))
        b.stop()
    finally:
        a.stop()


def test_a_sender_restarted_on_its_outbox_sends_what_it_had(broker, tmp_path):
    rx = Receiver()
    broker.kill()  # down at start: the robot runs anyway and queues
    a = link(broker, tmp_path, "zerg1", Receiver())
    for i in range(1, 31):
        a.send("station", "s", str(i).encode())
    epoch = a.outbox.epoch
    a.stop()
    broker.start()
    b = link(broker, tmp_path, "station", rx)
    a = link(broker, tmp_path, "zerg1", Receiver())
    try:
        assert a.outbox.epoch == epoch
        assert wait(lambda: len(rx.seqs()) == 30)
        assert rx.seqs() == list(range(1, 31))
    finally:
        a.stop()
        b.stop()


def test_latest_streams_keep_only_the_newest(broker, tmp_path):
    rx = Receiver()
    broker.kill()
    a = link(broker, tmp_path, "zerg1", Receiver())
    try:
        for i in range(1, 21):
            a.send("station", "pose", str(i).encode(), mode=LATEST)
        assert a.queue_depth() == 1
        broker.start()
        b = link(broker, tmp_path, "station", rx)
        assert wait(lambda: rx.seqs("pose") == [20])
        b.stop()
    finally:
        a.stop()


def test_too_large_refused_and_a_failed_apply_comes_again(broker, tmp_path):
    rx = Receiver(fail_once=[3])
    b = link(broker, tmp_path, "station", rx)
    a = link(broker, tmp_path, "zerg1", Receiver(), max_message_bytes=1000)
    try:
        with pytest.raises(ValueError):
            a.send("station", "s", b"x" * 1001)
        assert a.stats.refused_large == 1
        for i in range(1, 6):
            a.send("station", "s", str(i).encode())
        assert wait(lambda: len(rx.seqs()) == 5)
        assert rx.seqs() == [1, 2, 3, 4, 5]
        assert wait(lambda: b.peers.get("zerg1") is True), "the station does not see zerg1 present"
    finally:
        a.stop()
        b.stop()


def test_queues_alone(tmp_path):
    o = Outbox(str(tmp_path / "o.db"))
    assert [o.put("b", "s", b"%d" % i, now=10.0 + i) for i in range(3)] == [1, 2, 3]
    assert [r[3] for r in o.due(20.0, 5.0)] == [1, 2, 3]
    o.mark_sent([r[0] for r in o.due(20.0, 5.0)], 20.0)
    assert o.due(21.0, 5.0) == [] and len(o.due(26.0, 5.0)) == 3  # resent after resend_after
    assert o.ack("b", "s", 2) == (1, 20.0) and o.depth() == 2 and o.oldest_age(20.0) == 10.0
    assert [r[3] for r in o.overdue("b", 30.0, 5.0, 10, sent_before=19.0)] == []  # none sent before the acked one
    assert [r[3] for r in o.overdue("b", 30.0, 5.0, 10, sent_before=21.0)] == [1, 3]
    with pytest.raises(ValueError):
        o.put("b", "s", b"", mode="sometimes")
    i = Inbox(str(tmp_path / "i.db"))
    assert i.offer("a", "e", "s", 2, "reliable", "", b"2", 0.0) == ([], False)  # early: parked
    assert i.offer("a", "e", "s", 2, "reliable", "", b"2", 0.0) == ([], True)
    ready, dup = i.offer("a", "e", "s", 1, "reliable", "", b"1", 0.0)
    assert [r[0] for r in ready] == [1, 2] and not dup
    for r in ready:
        i.applied("a", "e", "s", r[0])
    assert i.parked() == 0 and i.offer("a", "e", "s", 1, "reliable", "", b"1", 0.0) == ([], True)
    assert i.offer("a", "other-epoch", "s", 1, "reliable", "", b"1", 0.0)[0], "a new outbox is a new sequence"


def test_a_peer_whose_clock_is_seconds_off_is_reported(broker, tmp_path):
    a = link(broker, tmp_path, "zerg1", Receiver(), clock_period=0.2)
    o = LinkOptions("station", port=broker.port, keepalive=1.0, clock_period=0.2)
    b = TeamLink(o, str(tmp_path / "s_out.db"), str(tmp_path / "s_in.db"), Receiver(), log=lambda m: None,
                 clock=lambda: time.time() + 3.0)  # the command post's clock 3 s ahead
    b.start()
    try:
        assert wait(lambda: "station" in a.clock_offsets() and "zerg1" in b.clock_offsets())
        time.sleep(0.6)
        assert abs(a.clock_offsets()["station"] + 3.0) < 0.2, a.clock_offsets()
        assert abs(b.clock_offsets()["zerg1"] - 3.0) < 0.2, b.clock_offsets()
        assert set(a.clock_problems()) == {"station"}
    finally:
        a.stop()
        b.stop()


def test_a_refused_message_goes_again_while_the_rest_flows(broker, tmp_path):
    # The receiver refuses #3 once (as a bridge does while its subscribers connect); the stream goes on at 20 Hz.
    # #3 must go again resend_after after it was sent, not only once the acknowledgements of the rest stop.
    rx = Receiver(fail_once=[3])
    b = link(broker, tmp_path, "station", rx)
    a = link(broker, tmp_path, "zerg1", Receiver(), resend_after=1.0)
    try:
        assert wait(lambda: a.connected and b.connected)
        t0 = time.time()

        def produce():
            for i in range(1, 201):
                a.send("station", "s", str(i).encode())
                time.sleep(0.05)
        t = threading.Thread(target=produce)
        t.start()
        assert wait(lambda: len(rx.seqs()) >= 3, 8.0), "#3 waited for the stream to end"
        assert time.time() - t0 < 5.0
        t.join()
        assert wait(lambda: len(rx.seqs()) == 200)
        assert rx.seqs() == list(range(1, 201))
    finally:
        a.stop()
        b.stop()


def test_delivery_table_counts_live_and_late_in_mission_time(broker, tmp_path):
    # Mission time is a clock the test moves: messages applied within late_after of their production are live, the
    # ones held while the receiver was away are late, with their delay.
    mission = [100.0]

    def clock():
        return mission[0]

    rx = Receiver()
    a = link(broker, tmp_path, "zerg1", Receiver(), mission_clock=clock, late_after=2.0)
    b = link(broker, tmp_path, "station", rx, mission_clock=clock, late_after=2.0)
    try:
        assert wait(lambda: a.connected and b.connected)
        for i in range(1, 6):
            a.send("station", "s", str(i).encode())
        assert wait(lambda: len(rx.seqs()) == 5)
        b.stop()
        for i in range(6, 9):  # produced at mission time 100 while the station is away ...
            a.send("station", "s", str(i).encode())
        mission[0] = 130.0     # ... and applied 30 s later
        rx2 = Receiver()
        b = link(broker, tmp_path, "station", rx2, mission_clock=clock, late_after=2.0)  # on the same inbox
        assert wait(lambda: len(rx2.seqs()) == 3) and wait(lambda: a.queue_depth() == 0)
        t = b.delivery_table()["from"]["zerg1"]
        assert (t["applied"], t["live"], t["late"]) == (3, 0, 3)  # a new process counts what it applied itself
        assert t["max_delay_s"] == pytest.approx(30.0) and t["mean_late_delay_s"] == pytest.approx(30.0)
        sent = a.delivery_table()["to"]["station"]
        assert sent == {"produced": 8, "acknowledged": 8}
    finally:
        a.stop()
        b.stop()


def test_an_outbox_written_before_mission_time_is_read(tmp_path):
    # A robot's outbox from the version without the mission column: opened, the column added, its messages kept.
    import sqlite3
    path = str(tmp_path / "old.db")
    db = sqlite3.connect(path)
    db.executescript("""
        CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT); INSERT INTO meta VALUES('epoch', 'e1');
        CREATE TABLE streams(dest TEXT, stream TEXT, last_seq INTEGER, PRIMARY KEY(dest, stream));
        CREATE TABLE outbox(id INTEGER PRIMARY KEY AUTOINCREMENT, dest TEXT, stream TEXT, seq INTEGER, mode TEXT,
                            type TEXT, payload BLOB, created REAL, sent REAL, attempts INTEGER DEFAULT 0);
        INSERT INTO streams VALUES('station', 's', 1);
        INSERT INTO outbox(dest, stream, seq, mode, type, payload, created) VALUES('station', 's', 1, 'reliable', '', x'31', 5.0);
    """)
    db.commit()
    db.close()
    o = Outbox(path)
    assert o.epoch == "e1" and o.depth() == 1
    assert o.put("station", "s", b"2", now=6.0, mission=42.0) == 2
    rows = o.unsent("station", 10)
    assert [(r[3], r[8]) for r in rows] == [(1, None), (2, 42.0)]
    o.close()


def test_a_compressed_stream_carries_large_data_under_the_limit(broker, tmp_path):
    # A local grid: 200 KB, mostly unknown cells, over a 64 KB link limit raw, well under it compressed.
    got = []
    a = link(broker, tmp_path, "zerg1", Receiver(), max_message_bytes=64 * 1024)
    b = link(broker, tmp_path, "station", lambda s, st, t, p, c: got.append((st, p)))
    try:
        assert wait(lambda: a.connected and b.connected)
        grid = bytes([255]) * 150000 + bytes(range(256)) * 200
        with pytest.raises(ValueError):
            a.send("station", "grid_raw", grid, LATEST)
        a.compress("grid")
        a.send("station", "grid", grid, LATEST)
        assert wait(lambda: len(got) == 1)
        assert got[0] == ("grid", grid), "decompressed to the very bytes"
        assert a.stats.refused_large == 1
    finally:
        a.stop()
        b.stop()


def test_a_parked_message_that_fails_to_apply_is_not_stranded(broker, tmp_path):
    # #3 is refused once: #4 to #8 arrive early, are parked and acknowledged. When #3 comes again the parked ones are
    # applied after it; #5 is refused then too (a subscriber dropped for a moment). #5 was acknowledged when parked,
    # so its sender will not send it again: the receiver itself must take it up again, or the stream stalls.
    rx = Receiver(fail_once=[3, 5])
    b = link(broker, tmp_path, "station", rx)
    a = link(broker, tmp_path, "zerg1", Receiver(), resend_after=1.0)
    try:
        assert wait(lambda: a.connected and b.connected)
        for i in range(1, 9):
            a.send("station", "s", str(i).encode())
            time.sleep(0.05)
        assert wait(lambda: len(rx.seqs()) == 8, 15.0), "got %s" % rx.seqs()
        assert rx.seqs() == list(range(1, 9))
    finally:
        a.stop()
        b.stop()
