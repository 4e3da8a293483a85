"""The routing table of a team-link bridge (config/*.yaml), ROS-free: which ROS topics cross, in which direction, to
or from which peer, how (reliable or latest) and how often at most.

A route:
  topic: /{agent}/rfid/edges        ROS topic; {agent} is this bridge's agent, {peer} the route's peer
  type: rescue_msgs/RfidEdge        ROS message type
  direction: out | in               out: subscribed here, sent to the peer; in: received from the peer, published here
  peers: [station]                  names, or "{peers}" for the bridge's peer list (the command post's robots)
  mode: reliable | latest           reliable: every message in order; latest: only the newest (poses, status)
  max_rate: 0                       Hz, out routes: at most this many messages a second (0: all)
  latch: false                      in routes: publish latched
  compress: false                   out routes: zlib-compress what crosses (large data: grids, images)
  local: /link/{peer}/rfid/edges    the ROS topic on this master, when it is not `topic` (the name that crosses):
                                    the simulator's demo runs every agent on one master, where the command post
                                    must not hear the robots' own topics
"""
from rescue_link.queues import MODES, RELIABLE


class Route:
    def __init__(self, topic, type_name, direction, peer, mode=RELIABLE, max_rate=0.0, latch=False, local=None,
                 compress=False):
        self.topic, self.type, self.direction, self.peer = topic, type_name, direction, peer
        self.mode, self.max_rate, self.latch, self.compress = mode, float(max_rate), bool(latch), bool(compress)
        self.local = local or topic  # the ROS topic on this master

    def __repr__(self):
        return "Route(%s %s %s %s %s)" % (self.direction, self.topic, self.peer, self.type, self.mode)


def expand(entries, agent, peers):
    """The YAML list of routes for this agent, with {agent} / {peer} substituted and "{peers}" expanded. Raises
    ValueError saying which entry is wrong."""
    out = []
    for n, e in enumerate(entries or []):
        where = "route %d (%s)" % (n, e.get("topic", "no topic") if isinstance(e, dict) else e)
        if not isinstance(e, dict):
            raise ValueError("%s: not a mapping" % where)
        for key in ("topic", "type", "direction"):
            if not e.get(key):
                raise ValueError("%s: '%s' missing" % (where, key))
        if e["direction"] not in ("out", "in"):
            raise ValueError("%s: direction must be out or in, not %r" % (where, e["direction"]))
        mode = e.get("mode", RELIABLE)
        if mode not in MODES:
            raise ValueError("%s: mode must be one of %s, not %r" % (where, MODES, mode))
        if "/" not in e["type"]:
            raise ValueError("%s: type must be package/Message, not %r" % (where, e["type"]))
        names = e.get("peers", ["station"])
        if names == "{peers}" or names == ["{peers}"]:
            names = list(peers)
        if isinstance(names, str):
            names = [names]
        rate = float(e.get("max_rate", 0.0))
        if rate < 0:
            raise ValueError("%s: max_rate must be >= 0" % where)
        for p in names:
            def sub(name):
                return name.replace("{agent}", agent).replace("{peer}", p) if name else name
            out.append(Route(sub(e["topic"]), e["type"], e["direction"], p, mode, rate, e.get("latch", False),
                             sub(e.get("local")), e.get("compress", False)))
    keys = [(r.direction, r.topic, r.peer) for r in out]
    dup = {k for k in keys if keys.count(k) > 1}
    if dup:
        raise ValueError("routes declared twice: %s" % sorted(dup))
    return out
