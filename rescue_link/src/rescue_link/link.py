"""One end of the team link over MQTT (Mosquitto, through paho-mqtt), ROS-free.

Each agent (a robot, the command post) is one MQTT client with a fixed client id and a persistent session
(clean_session off), so the broker queues QoS 1 messages for an agent that is out of reach. On top of that, the
durability is end to end (queues.py): a message stays in the sender's outbox until the receiver's acknowledgement
comes back, and is sent again after `resend_after` s and after every reconnection; the receiver applies each once, in
order per stream. So a broker killed with -9 (losing what it had not saved), a bridge killed and restarted, or a link
down for minutes lose nothing and apply nothing twice.

Topics on the broker (`<root>` is "rescue"):
  <root>/<receiver>/data/<sender>   a message: a JSON header, a NUL byte, the payload (a serialized ROS message,
                                    zlib-compressed when the header's codec says so)
  <root>/<sender>/ack/<receiver>    the receiver's acknowledgements: JSON {"epoch": ..., "acks": [[stream, seq]]}
  <root>/presence/<agent>           retained "1" while connected, "0" (the last will) when the link is gone
  <root>/clock/<agent>              the agent's wall clock every clock_period s (QoS 0): each peer's clock offset is
                                    the smallest (receipt - send) time over the last ones (latency only adds), so a
                                    host whose clock is seconds off is reported, and its stamps not trusted blindly
"""
import json
import threading
import time
import zlib

import paho.mqtt.client as mqtt

from rescue_link.queues import Inbox, Outbox, RELIABLE


class LinkOptions:
    def __init__(self, name, host="127.0.0.1", port=1883, root="rescue", keepalive=5.0, resend_after=5.0,
                 max_message_bytes=256 * 1024, pump_period=0.05, batch=50, reconnect_min=0.2, reconnect_max=5.0,
                 clock_period=2.0, clock_tolerance=0.5, clock_window=10, window=200, late_after=2.0):
        self.name = name                            # this agent; its MQTT client id
        self.host, self.port = host, port           # the broker
        self.root = root
        self.keepalive = keepalive                  # s, MQTT keep-alive: a dead link is noticed within 1.5 x this
        self.resend_after = resend_after            # s without an end-to-end acknowledgement before a resend
        self.max_message_bytes = max_message_bytes  # larger payloads are refused (ValueError), not sent
        self.pump_period = pump_period              # s between looks at the outbox
        self.batch = batch                          # messages sent per look at most
        self.reconnect_min, self.reconnect_max = reconnect_min, reconnect_max  # s, back-off between attempts
        self.window = window                        # messages per receiver unacknowledged at most
        self.clock_period = clock_period            # s between clock messages
        self.clock_tolerance = clock_tolerance      # s, a peer's clock offset beyond this is reported
        self.clock_window = clock_window            # clock messages an offset estimate looks at
        # s of mission time: a message applied later than this after it was produced was delivered late (an outage)
        self.late_after = late_after


class LinkStats:
    def __init__(self):
        self.sent = 0            # publications, resends included
        self.resent = 0
        self.acked = 0           # messages acknowledged end to end
        self.received = 0        # messages that arrived, duplicates included
        self.applied = 0
        self.duplicates = 0      # arrived again after being applied or parked (acknowledged, not applied)
        self.malformed = 0
        self.apply_failures = 0  # the application refused (retried when resent)
        self.refused_large = 0
        self.connects = 0
        self.disconnects = 0
        self.max_delay = 0.0     # s, longest production-to-application time (both clocks of this machine in tests)


class PeerDelivery:
    """What one peer sent this agent and what was applied of it, in mission time (the clock given as mission_clock:
    ROS time, simulated in the simulator; wall time otherwise)."""

    def __init__(self):
        self.applied = 0
        self.live = 0            # applied within late_after of being produced
        self.late = 0
        self.max_delay = 0.0     # s
        self.delay_sum = 0.0     # s, over the late ones

    def as_dict(self):
        return {"applied": self.applied, "live": self.live, "late": self.late, "max_delay_s": round(self.max_delay, 3),
                "mean_late_delay_s": round(self.delay_sum / self.late, 3) if self.late else 0.0}


def _split(payload):
    i = payload.index(b"\0")
    return json.loads(payload[:i].decode("utf-8")), payload[i + 1:]


class TeamLink:
    """apply(sender, stream, type_name, payload, created) is called for every message, once, in order per stream,
    from the MQTT network thread; it must not block for long. It returns nothing; an exception is logged and the
    message is applied again when it is resent (not acknowledged)."""

    def __init__(self, options, outbox_path, inbox_path, apply, log=print, clock=time.time, mission_clock=None):
        self.o = options
        self.mission_clock = mission_clock or clock
        self.produced = {}  # receiver -> messages stored for it by this process (what the delivery table counts)
        self.delivery = {}  # sender -> PeerDelivery
        self.acked_by = {}  # receiver -> messages it acknowledged
        self.compressed = set()  # streams sent zlib-compressed (large data: grids, images)
        self.outbox = Outbox(outbox_path)
        self.inbox = Inbox(inbox_path)
        self.apply = apply
        self.log = log
        self.clock = clock
        self.stats = LinkStats()
        self.connected = False
        self.peers = {}  # agent -> connected (from the retained presence messages)
        self._clock_samples = {}  # agent -> recent (receipt - send) s
        self._stop = threading.Event()
        self._last_ack = {}    # receiver -> when its last acknowledgement came (this clock)
        self._acked_sent = {}  # receiver -> the latest send time of a message it acknowledged
        self._lock = threading.Lock()
        c = mqtt.Client(client_id=options.name, clean_session=False, protocol=mqtt.MQTTv311)
        c.on_connect = self._on_connect
        c.on_disconnect = self._on_disconnect
        c.on_message = self._on_message
        c.reconnect_delay_set(options.reconnect_min, options.reconnect_max)
        c.max_inflight_messages_set(options.batch * 2)
        c.max_queued_messages_set(0)
        c.will_set(self._presence(options.name), b"0", qos=1, retain=True)
        self._client = c
        self._pump = threading.Thread(target=self._run_pump, name="team_link_pump", daemon=True)

    def _presence(self, agent):
        return "%s/presence/%s" % (self.o.root, agent)

    # -- life cycle ---------------------------------------------------------------------------------------------
    def start(self):
        """Starts connecting (in the background: a broker that is down at start is tried again with back-off)."""
        self._client.connect_async(self.o.host, self.o.port, keepalive=max(1, int(round(self.o.keepalive))))
        self._client.loop_start()
        self._pump.start()

    def stop(self):
        self._stop.set()
        if self._pump.is_alive():
            self._pump.join(2.0)
        try:
            if self.connected:
                self._client.publish(self._presence(self.o.name), b"0", qos=1, retain=True).wait_for_publish(1.0)
        except (RuntimeError, ValueError):
            pass
        self._client.disconnect()
        self._client.loop_stop()
        self.outbox.close()
        self.inbox.close()

    # -- sending ------------------------------------------------------------------------------------------------
    def compress(self, stream):
        """stream's messages cross zlib-compressed (the limit applies to what crosses)."""
        self.compressed.add(stream)

    def send(self, dest, stream, payload, mode=RELIABLE, type_name="", created=None):
        """Stores the message for dest (on disk when this returns) and lets the pump send it. Returns its seq."""
        size = len(zlib.compress(payload)) if stream in self.compressed else len(payload)
        if size > self.o.max_message_bytes:
            self.stats.refused_large += 1
            raise ValueError("%d bytes%s on %s: over the link's limit of %d" % (
                size, " compressed" if stream in self.compressed else "", stream, self.o.max_message_bytes))
        seq = self.outbox.put(dest, stream, payload, mode, type_name, self.clock() if created is None else created,
                              self.mission_clock())
        self.produced[dest] = self.produced.get(dest, 0) + 1
        return seq

    def _run_pump(self):
        next_clock = 0.0
        while not self._stop.wait(self.o.pump_period):
            if not self.connected:
                continue
            try:
                if time.monotonic() >= next_clock:
                    next_clock = time.monotonic() + self.o.clock_period
                    self._client.publish("%s/clock/%s" % (self.o.root, self.o.name),
                                         json.dumps({"t": self.clock()}).encode("utf-8"), qos=0)
                self._pump_once()
            except Exception as e:  # a closed database at shutdown, a broker gone mid-publish: next round
                self.log("team_link: send failed: %s" % e)

    def _pump_once(self):
        # Flow control per receiver: at most `window` messages unacknowledged; resends only when that receiver's
        # acknowledgements have stopped for resend_after (while they come, the rest is on its way, only slower:
        # resending it would flood a slow receiver with duplicates and slow it down further).
        now = self.clock()
        rows, resends = [], set()
        for dest in self.outbox.destinations():
            if now - self._last_ack.get(dest, 0.0) >= self.o.resend_after:
                again = self.outbox.overdue(dest, now, self.o.resend_after, self.o.batch)
            elif dest in self._acked_sent:
                # Acknowledgements flow, but a message sent before one that was acknowledged is still waiting: the
                # receiver did not take it (refused, lost with a broker); it goes again, alone, not the whole window.
                again = self.outbox.overdue(dest, now, self.o.resend_after, self.o.batch, self._acked_sent[dest])
            else:
                again = []
            rows += again
            resends.update(r[0] for r in again)
            room = self.o.window - self.outbox.in_flight(dest)
            if room > 0:
                rows += self.outbox.unsent(dest, min(room, self.o.batch))
        sent = []
        for rid, dest, stream, seq, mode, type_name, payload, created, mission in rows:
            fields = {"epoch": self.outbox.epoch, "stream": stream, "seq": seq, "mode": mode, "type": type_name,
                      "created": created, "mission": mission}
            body = bytes(payload)
            if stream in self.compressed:
                body, fields["codec"] = zlib.compress(body), "zlib"
            head = json.dumps(fields).encode("utf-8")
            info = self._client.publish("%s/%s/data/%s" % (self.o.root, dest, self.o.name), head + b"\0" + body, qos=1)
            if info.rc != mqtt.MQTT_ERR_SUCCESS:
                break  # not connected after all: the rest waits
            sent.append(rid)
        if sent:
            self.outbox.mark_sent(sent, now)
            self.stats.sent += len(sent)
            self.stats.resent += sum(1 for rid in sent if rid in resends)

    # -- MQTT callbacks (network thread) ------------------------------------------------------------------------
    def _on_connect(self, client, userdata, flags, rc):
        if rc != 0:
            self.log("team_link: broker %s:%d refused the connection (%s)" % (self.o.host, self.o.port,
                                                                              mqtt.connack_string(rc)))
            return
        self.stats.connects += 1
        client.subscribe([("%s/%s/data/+" % (self.o.root, self.o.name), 1),
                          ("%s/%s/ack/+" % (self.o.root, self.o.name), 1),
                          ("%s/presence/+" % self.o.root, 1), ("%s/clock/+" % self.o.root, 0)])
        client.publish(self._presence(self.o.name), b"1", qos=1, retain=True)
        # What was sent before may have died with the connection or the broker: send it all again.
        self.outbox.resend_all()
        self.connected = True
        self.log("team_link: %s connected to %s:%d (session %s)" % (
            self.o.name, self.o.host, self.o.port, "resumed" if flags.get("session present") else "new"))

    def _on_disconnect(self, client, userdata, rc):
        if self.connected:
            self.stats.disconnects += 1
            self.log("team_link: %s lost the broker (%s); queueing" % (self.o.name, mqtt.error_string(rc)))
        self.connected = False

    def _on_message(self, client, userdata, msg):
        parts = msg.topic.split("/")
        try:
            if len(parts) == 3 and parts[1] == "presence":
                self.peers[parts[2]] = msg.payload == b"1"
            elif len(parts) == 3 and parts[1] == "clock":
                if parts[2] != self.o.name:
                    d = self.clock() - float(json.loads(msg.payload.decode("utf-8"))["t"])
                    w = self._clock_samples.setdefault(parts[2], [])
                    w.append(d)
                    del w[:-self.o.clock_window]
            elif len(parts) == 4 and parts[2] == "ack":
                self._on_ack(json.loads(msg.payload.decode("utf-8")), parts[3])
            elif len(parts) == 4 and parts[2] == "data":
                self._on_data(parts[3], msg.payload)
            else:
                self.stats.malformed += 1
        except (ValueError, KeyError, TypeError, UnicodeDecodeError) as e:
            self.stats.malformed += 1
            self.log("team_link: malformed message on %s dropped (%s)" % (msg.topic, e))

    def _on_ack(self, body, receiver):
        if body.get("epoch") != self.outbox.epoch:
            return  # for an outbox this agent no longer has
        self._last_ack[receiver] = self.clock()
        for stream, seq in body["acks"]:
            gone, sent = self.outbox.ack(receiver, stream, int(seq))
            self.stats.acked += gone
            self.acked_by[receiver] = self.acked_by.get(receiver, 0) + gone
            if sent is not None:
                self._acked_sent[receiver] = max(self._acked_sent.get(receiver, 0.0), sent)

    def _on_data(self, sender, payload):
        head, body = _split(payload)
        if head.get("codec") == "zlib":
            try:
                body = zlib.decompress(body)
            except zlib.error as e:
                raise ValueError("undecodable zlib payload: %s" % e)
        epoch, stream, seq = head["epoch"], head["stream"], int(head["seq"])
        self.stats.received += 1
        ready, duplicate = self.inbox.offer(sender, epoch, stream, seq, head.get("mode", RELIABLE),
                                            head.get("type", ""), body, float(head.get("created", 0.0)),
                                            head.get("mission"))
        if duplicate:
            self.stats.duplicates += 1
        for s, type_name, data, created, mission in ready:
            try:
                self.apply(sender, stream, type_name, data, created)
            except Exception as e:
                self.stats.apply_failures += 1
                if self.stats.apply_failures <= 5 or self.stats.apply_failures % 100 == 0:
                    self.log("team_link: applying %s #%d from %s failed (%s); it will come again (%d so far)" % (
                        stream, s, sender, e, self.stats.apply_failures))
                return  # not acknowledged: resent, applied then
            self.inbox.applied(sender, epoch, stream, s)
            self.stats.applied += 1
            self.stats.max_delay = max(self.stats.max_delay, self.clock() - created)
            self._count_delivery(sender, mission)
        ack = json.dumps({"epoch": epoch, "acks": [[stream, seq]]}).encode("utf-8")
        self._client.publish("%s/%s/ack/%s" % (self.o.root, sender, self.o.name), ack, qos=1)

    def _count_delivery(self, sender, mission):
        d = self.delivery.setdefault(sender, PeerDelivery())
        d.applied += 1
        if mission is None:
            return  # from an older sender: no mission time to measure against
        delay = max(0.0, self.mission_clock() - float(mission))
        d.max_delay = max(d.max_delay, delay)
        if delay <= self.o.late_after:
            d.live += 1
        else:
            d.late += 1
            d.delay_sum += delay

    # -- state ----------------------------------------------------------------------------------------------------
    def clock_offsets(self):
        """{peer: s its clock is behind this one's} (negative: ahead), from its recent clock messages: the smallest
        receipt - send time, which latency can only make larger."""
        return {p: min(w) for p, w in list(self._clock_samples.items()) if w}

    def clock_problems(self):
        """Peers whose clocks are off by more than clock_tolerance: {peer: offset s}."""
        return {p: d for p, d in self.clock_offsets().items() if abs(d) > self.o.clock_tolerance}

    def delivery_table(self):
        """{"to": {receiver: {"produced", "acknowledged"}}, "from": {sender: PeerDelivery.as_dict()}}: what this
        process produced for each receiver and what each sender's messages became here."""
        return {"to": {d: {"produced": n, "acknowledged": self.acked_by.get(d, 0)} for d, n in sorted(self.produced.items())},
                "from": {p: d.as_dict() for p, d in sorted(self.delivery.items())}}

    def queue_depth(self):
        return self.outbox.depth()

    def oldest_unsent_age(self):
        return self.outbox.oldest_age(self.clock())
