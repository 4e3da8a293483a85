"""The team link in a demo run (rescue_link): what each agent's bridge produced for the command post, what the
command post's bridge applied of it (live or late, with the delay in mission time), what was lost, and whether the
station's graph at the end is the one a perfect link would have given (the perfect-link station beside it)."""
import json
import math

GRAPH_TOPICS = {"station": "/station/rfid_graph", "perfect_link": "/perfect_link/rfid_graph"}


def read(path, station="station"):
    """From the bag: {"bridges": {agent: {key: value}}, "gate": {key: value} or None, "graphs": {name: {uid: [(x, y)]}},
    "chi2": {name: chi2}}; bridges holds each team_link's last diagnostics (values as strings, the delivery table
    parsed under "delivery")."""
    import rosbag
    bridges, gate, graphs, chi2 = {}, None, {}, {}
    with rosbag.Bag(path) as bag:
        topics = bag.get_type_and_topic_info().topics
        wanted = [t for t in ["/diagnostics"] + list(GRAPH_TOPICS.values()) if t in topics]
        for topic, m, _ in bag.read_messages(topics=wanted):
            if topic == "/diagnostics":
                for st in m.status:
                    if st.name.startswith("team_link: "):
                        v = {kv.key: kv.value for kv in st.values}
                        v["_message"] = st.message
                        try:
                            v["delivery"] = json.loads(v.get("delivery (json)", "{}"))
                        except ValueError:
                            v["delivery"] = {}
                        bridges[st.name[len("team_link: "):]] = v
                    elif st.name == "radio_gate":
                        gate = dict({kv.key: kv.value for kv in st.values}, _message=st.message)
            else:
                name = [k for k, t in GRAPH_TOPICS.items() if t == topic][0]
                g = {}
                for n in m.nodes:  # every observation of a tag is a vertex: all of them, by tag
                    g.setdefault(n.uid, []).append((n.pose.x, n.pose.y))
                graphs[name] = g
                chi2[name] = m.chi2
    return {"bridges": bridges, "gate": gate, "graphs": graphs, "chi2": chi2, "station": station}


def table(link):
    """Per agent: produced, delivered (live, late), mean and max delay of the late ones (s of mission time), lost,
    still queued at the end. Lost = produced - delivered - still queued (0 when nothing went missing)."""
    bridges, station = link["bridges"], link["station"]
    received = bridges.get(station, {}).get("delivery", {}).get("from", {})
    rows = []
    for agent in sorted(a for a in bridges if a != station):
        b = bridges[agent]
        produced = b.get("delivery", {}).get("to", {}).get(station, {}).get("produced", 0)
        r = received.get(agent, {})
        queued = int(b.get("queue depth", 0))
        delivered = r.get("applied", 0)
        rows.append({"agent": agent, "produced": produced, "delivered": delivered, "live": r.get("live", 0),
                     "late": r.get("late", 0), "mean_late_delay_s": r.get("mean_late_delay_s", 0.0),
                     "max_delay_s": r.get("max_delay_s", 0.0), "queued_at_end": queued,
                     "lost": produced - delivered - queued, "disconnects": int(b.get("disconnects", 0)),
                     "duplicates_not_applied": int(bridges.get(station, {}).get("duplicates (not applied again)", 0))})
    return rows


def graph_difference(link):
    """The station's last graph against the perfect-link station's: per tag, the mean position of its observations
    (the tag's estimate; the observations' order in the message is the arrival order, which differs), the largest
    distance between the two (m), tags whose number of observations differs, and tags only one graph has. None
    without both graphs."""
    g = link["graphs"]
    if "station" not in g or "perfect_link" not in g:
        return None
    a, b = g["station"], g["perfect_link"]
    common = set(a) & set(b)

    def mean(ps):
        return (sum(p[0] for p in ps) / len(ps), sum(p[1] for p in ps) / len(ps))

    d = 0.0
    for u in common:
        (xa, ya), (xb, yb) = mean(a[u]), mean(b[u])
        d = max(d, math.hypot(xa - xb, ya - yb))
    return {"tags": len(common), "observations": sum(len(a[u]) for u in common), "max_distance_m": d,
            "observations_differ": sorted(u for u in common if len(a[u]) != len(b[u])),
            "only_station": sorted(set(a) - set(b)), "only_perfect_link": sorted(set(b) - set(a)),
            "chi2": link["chi2"].get("station"), "chi2_perfect_link": link["chi2"].get("perfect_link")}


def section(L, link, summary, radio_fraction):
    """Markdown for the report; adds summary["team_link"]."""
    rows = table(link)
    diff = graph_difference(link)
    summary["team_link"] = {"agents": rows, "graph": diff, "gate": link["gate"]}
    L.append("## Team link: radio-true delivery to the command post\n")
    if not rows:
        L.append("No team_link bridge reported in this run (radio_link:=false): everything went over the one ROS "
                 "master.\n")
        return
    gate = link["gate"] or {}
    L.append("Every agent's RFID edges, odometry (2 Hz) and victim reports reached the command post only through its "
             "`team_link` bridge (rescue_link: MQTT, Mosquitto, an outbox on disk, end-to-end acknowledgements), and "
             "only while the simulated radio linked the agent to the command post: the radio gate opened and closed "
             "each agent's TCP path to the broker (%s). When the mission ended the team came back into reach and the "
             "run ended once every outbox was empty (%s). Delays are in mission time, from production on the agent "
             "to application at the command post; *late* means more than 2 s.\n" % (
                 gate.get("proxies", "proxies"), gate.get("_message", "no gate report")))
    L.append("| agent | radio link up | produced | delivered | live | late | mean late delay (s) | max delay (s) | "
             "link losses | queued at end | **lost** |")
    L.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        frac = radio_fraction.get(r["agent"])
        L.append("| %s | %s | %d | %d | %d | %d | %.1f | %.1f | %d | %d | **%d** |" % (
            r["agent"], "%.0f %%" % (100 * frac) if frac is not None else "-", r["produced"], r["delivered"], r["live"],
            r["late"], r["mean_late_delay_s"], r["max_delay_s"], r["disconnects"], r["queued_at_end"], r["lost"]))
    L.append("")
    L.append("Duplicates that reached the command post and were not applied again: %d." % rows[0]["duplicates_not_applied"])
    if diff is None:
        L.append("\nThe perfect-link station's graph is not in the bag: no comparison.\n")
    else:
        differ = diff["only_station"] or diff["only_perfect_link"] or diff["observations_differ"]
        L.append("\n**The station's graph at the end against the perfect-link graph** (a second station fed by the "
                 "agents' own topics, as if the radio never failed): %d tags with %d observations in both, largest "
                 "distance between a tag's two estimates **%.4f m**; χ² %.4f against %.4f%s.\n" % (
                     diff["tags"], diff["observations"], diff["max_distance_m"], diff["chi2"] or 0.0,
                     diff["chi2_perfect_link"] or 0.0,
                     "" if not differ else
                     "; only in the station's: %s; only in the perfect link's: %s; observed a different number of "
                     "times: %s" % (diff["only_station"] or "none", diff["only_perfect_link"] or "none",
                                    diff["observations_differ"] or "none")))
    L.append("What else the command post uses still comes over the shared ROS master of this one-machine demo: the "
             "global grid's laser scans and the monitoring agent's view of the robots' exploration (on a real team "
             "those would be routes of the robots' tables too, rescue_link/config/routes/robot.yaml).\n")
