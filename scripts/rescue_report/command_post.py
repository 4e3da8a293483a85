"""The report's command-post section: what the responders' wearables delivered through the GPX protocol, read from the
command post's mission store (maps/mission.db) and the wearables' own queues (maps/<agent>_wearable_queue.db), both
SQLite, opened read-only. Every figure is counted from those files and compared with the bag's ground truth."""
import json
import math
import os
import sqlite3

from . import metrics


def _open(path):
    if not os.path.exists(path):
        return None
    return sqlite3.connect("file:%s?mode=ro" % path, uri=True)


def _count(db, sql, args=()):
    try:
        return db.execute(sql, args).fetchone()[0]
    except sqlite3.Error:
        return None


def read(out):
    """{agent: {batches, points [(t, x, y)], waypoints [dict], queue {produced, acked, rejected, pending}}} or None."""
    maps = os.path.join(out, "maps")
    store = _open(os.path.join(maps, "mission.db"))
    if store is None:
        return None
    agents = {}
    for (name,) in store.execute("SELECT name FROM agents ORDER BY name"):
        a = agents[name] = {}
        a["batches"] = _count(store, "SELECT COUNT(*) FROM batches WHERE agent=?", (name,))
        a["points"] = [tuple(r) for r in store.execute("SELECT t, x, y FROM track_points WHERE agent=? ORDER BY t",
                                                       (name,))]
        a["waypoints"] = [dict(t=t, x=x, y=y, name=n, report=json.loads(r) if r else None) for t, x, y, n, r in
                          store.execute("SELECT t, x, y, name, report FROM waypoints WHERE agent=? ORDER BY t",
                                        (name,))]
        a["rfid"] = _count(store, "SELECT COUNT(*) FROM rfid_observations WHERE agent=?", (name,))
        dropped = {"untimed": 0, "outside_area": 0, "too_fast": 0}
        for (answer,) in store.execute("SELECT answer FROM batches WHERE agent=?", (name,)):
            for k, v in json.loads(answer).get("dropped", {}).items():
                dropped[k] = dropped.get(k, 0) + v
        a["dropped"] = dropped
        q = _open(os.path.join(maps, "%s_wearable_queue.db" % name))
        if q is not None:
            a["queue"] = {"acked": _count(q, "SELECT COUNT(*) FROM acked"),
                          "rejected": _count(q, "SELECT COUNT(*) FROM rejected"),
                          "pending": _count(q, "SELECT COUNT(*) FROM outbox")}
            q.close()
    store.close()
    return agents


def _kind(report):
    if not report:
        return "plain"
    for k, name in (("victims", "victim"), ("blockades", "blockade"), ("fires", "fire"), ("sound_evidence", "sound"),
                    ("rfids", "tag read")):
        if report.get(k):
            return name
    return "explored" if report.get("explored_radius") is not None else "plain"


def _placed(w, item):
    p, b = item.get("proximity"), item.get("bearing")
    if p is None:
        return w["x"], w["y"]
    b = math.radians(b or 0)
    return w["x"] + p * math.sin(b), w["y"] + p * math.cos(b)


def section(L, out, scenario, run, t0, summary):
    agents = read(out)
    L.append("## Command post: the responders' wearables\n")
    if agents is None:
        L.append("The run has no mission store (`maps/mission.db`): the command post did not run.\n")
        return
    L.append("Each responder's wearable (`rescue_command/wearable_feed`) sends its dead-reckoned track (1 fix/s), the "
             "tags its glove reads and its reports as GPX 1.1 batches with the rescue extension, through the "
             "store-and-forward client, to the command post's server, which validates and commits them to the mission "
             "store (`maps/mission.db`) before acknowledging. Counted from the store and the wearables' queue files; "
             "*track error* is the stored track's position RMS against the ground truth (the GPX round trip adds "
             "nothing to the PDR's own error when it matches the PDR's ATE above).\n")
    L.append("| responder | batches acknowledged | still queued | rejected | fixes stored | fixes dropped "
             "(untimed / outside / too fast) | tag reads | reports | track error RMS (m) |")
    L.append("|---|---:|---:|---:|---:|---|---:|---|---:|")
    rows, victims = {}, []
    for name, a in agents.items():
        q = a.get("queue", {})
        kinds = {}
        for w in a["waypoints"]:
            kinds[_kind(w["report"])] = kinds.get(_kind(w["report"]), 0) + 1
        truth = run.truth.get(name, [])
        errs = []
        for t, x, y in a["points"]:
            p = metrics.position_at(truth, t)
            if p:
                errs.append(math.hypot(x - p[0], y - p[1]))
        err = math.sqrt(sum(e * e for e in errs) / len(errs)) if errs else None
        d = a["dropped"]
        reports = ", ".join("%d %s" % (n, k) for k, n in sorted(kinds.items()) if k != "tag read") or "none"
        L.append("| %s | %s | %s | %s | %d | %d / %d / %d | %s | %s | %s |" % (
            name, a["batches"], q.get("pending", "n/a"), q.get("rejected", "n/a"), len(a["points"]), d["untimed"],
            d["outside_area"], d["too_fast"], a["rfid"], reports, "%.2f" % err if err is not None else "n/a"))
        rows[name] = {"batches": a["batches"], "pending": q.get("pending"), "rejected": q.get("rejected"),
                      "fixes": len(a["points"]), "dropped": d, "tag_reads": a["rfid"], "reports": kinds,
                      "track_error_rms_m": err}
        for w in a["waypoints"]:
            for v in (w["report"] or {}).get("victims", []):
                victims.append((name, w, v))
    L.append("")
    if victims:
        L.append("Victims reported by the responders, placed by the report's proximity and bearing from where the "
                 "responder's own estimate stood, against the nearest victim of the scenario:\n")
        L.append("| by | at (s) | description | placed at (m) | nearest true victim | error (m) | responder's own error "
                 "then (m) |")
        L.append("|---|---:|---|---|---|---:|---:|")
        out_v = []
        for name, w, v in victims:
            x, y = _placed(w, v)
            tv = min(scenario.get("victims", []), default=None, key=lambda tv: math.hypot(tv["x"] - x, tv["y"] - y))
            e = math.hypot(tv["x"] - x, tv["y"] - y) if tv else None
            p = metrics.position_at(run.truth.get(name, []), w["t"]) if w["t"] is not None else None
            own = math.hypot(w["x"] - p[0], w["y"] - p[1]) if p else None
            L.append("| %s | %.0f | %s | (%.1f, %.1f) | %s | %s | %s |" % (
                name, (w["t"] or t0) - t0, v.get("description") or "", x, y,
                "%d at (%.1f, %.1f)" % (tv.get("id", 0), tv["x"], tv["y"]) if tv else "none",
                "%.2f" % e if e is not None else "n/a", "%.2f" % own if own is not None else "n/a"))
            out_v.append({"by": name, "error_m": e, "responder_error_m": own})
        L.append("")
        summary["responder_victim_reports"] = out_v
    shots = [("status_page.png", "The command post's status page near the end of the mission (headless Chromium; "
              "`rescue_command/web`), as a browser at the command post showed it:")]
    for name, text in shots:
        if os.path.exists(os.path.join(out, name)):
            L.append(text + "\n")
            L.append("![status page](%s)\n" % name)
    exports = [n for n in ("mission.gpx", "mission.geojson", "global_grid.tif")
               if os.path.exists(os.path.join(out, "export", n))]
    if exports:
        L.append("The command post's exports at the end of the mission (`export/`): %s — GPX 1.1 with the rescue "
                 "extension (validated against the XSD before it was written), GeoJSON, the global grid as a "
                 "GeoTIFF in the azimuthal equidistant projection about the geo origin (the map frame).\n"
                 % ", ".join("[%s](export/%s)" % (n, n) for n in exports))
    summary["command_post"] = rows
    summary["command_post_exports"] = exports
