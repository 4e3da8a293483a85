#!/usr/bin/env python3
"""Turns a recorded demo run into out/: trajectories (CSV, GPX 1.1, KML), map and error plots, an error table and
report.md. Every figure is computed from the bag and the scenario file.

  demo_report.py --bag out/demo.bag --scenario rescue_sim/scenarios/demo.yaml --out out/

Frames: the simulator's map frame has x east and y north at the scenario's geo_origin; positions are converted to
WGS84 by solving the direct geodesic problem from that origin (GeographicLib), not by a flat-earth approximation.
"""
import argparse
import bisect
import csv
import datetime
import json
import math
import os
import sys
from xml.sax.saxutils import escape

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rosbag  # noqa: E402
import yaml  # noqa: E402
from geographiclib.geodesic import Geodesic  # noqa: E402

COLOURS = ["#e03c3c", "#2ca02c", "#3c78ff", "#ff9f00", "#c83cc8", "#17becf", "#8c564b", "#7f7f7f"]


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def read_bag(path):
    truth, odom, drops, radio, detections, starts = {}, {}, [], [], {}, {}
    corrected = {}  # agent -> the station's last corrected path [(t, x, y, yaw)]
    with rosbag.Bag(path) as bag:
        topics = bag.get_type_and_topic_info().topics
        wanted = [t for t in topics if t.endswith("/ground_truth") or t.endswith("/odom") or t.endswith("/wheel_odom") or
                  (t.startswith("/station/") and t.endswith("/corrected_path")) or t in ("/sim/tag_drops", "/sim/radio", "/tf_static") or t.endswith("/rfid/detections")]
        for topic, m, _ in bag.read_messages(topics=wanted):
            if topic.endswith("/ground_truth"):
                a = topic.split("/")[2]
                p = m.pose.pose.position
                truth.setdefault(a, []).append((m.header.stamp.to_sec(), p.x, p.y, yaw_of(m.pose.pose.orientation)))
            elif topic.endswith("/odom") or topic.endswith("/wheel_odom"):
                # <agent>/wheel_odom: the Zerg's wheel odometry alone, integrated beside the scan matcher as a baseline.
                a = topic.split("/")[1] + (" (wheel odometry alone)" if topic.endswith("/wheel_odom") else "")
                p = m.pose.pose.position
                c = m.pose.covariance
                odom.setdefault(a, []).append((m.header.stamp.to_sec(), p.x, p.y, yaw_of(m.pose.pose.orientation), c[0], c[7], c[35]))
            elif topic.endswith("/corrected_path"):
                corrected[topic.split("/")[2]] = [(p.header.stamp.to_sec(), p.pose.position.x, p.pose.position.y,
                                                   yaw_of(p.pose.orientation)) for p in m.poses]
            elif topic == "/sim/tag_drops":
                drops.append((m.header.stamp.to_sec(), m.agent, m.uid, m.pose.pose.position.x, m.pose.pose.position.y))
            elif topic == "/sim/radio":
                radio.append((m.header.stamp.to_sec(), [(l.a, l.b, l.connected) for l in m.links]))
            elif topic.endswith("/rfid/detections"):
                detections.setdefault(m.agent, set()).add(m.uid)
            elif topic == "/tf_static":
                for t in m.transforms:
                    if t.header.frame_id == "map" and t.child_frame_id.endswith("/odom"):
                        starts[t.child_frame_id[:-5]] = (t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation))
    return truth, odom, drops, radio, detections, starts, corrected


DRIVERS = ("hokuyo", "hokuyo_tilt", "xsens", "mcu", "rfid_reader")


def driver_status(path):
    """The last diagnostics of each robot's device drivers: {agent: {driver: {key: value}}}, and whether the run
    went through the device emulators (the simulator's outputs under /<agent>/device/)."""
    last, emulated = {}, set()
    with rosbag.Bag(path) as bag:
        topics = bag.get_type_and_topic_info().topics
        emulated = {t.split("/")[1] for t in topics if t.startswith("/") and "/device/" in t}
        if "/diagnostics" not in topics:
            return last, emulated
        for _, m, _ in bag.read_messages(topics=["/diagnostics"]):
            for st in m.status:
                head = st.name.split(":")[0]
                if "/" not in head or ": " not in st.name or st.name.endswith("Frequency Status"):
                    continue
                agent, node = head.split("/")[-2:]
                if node in DRIVERS:
                    last.setdefault(agent, {})[node] = dict({kv.key: kv.value for kv in st.values}, _message=st.message)
    return last, emulated


def height_errors(path, agent):
    """The 3D pose tracker's height (<agent>/pose3d) against the true ground height under the agent: (RMS, final)."""
    truth, est = [], []
    with rosbag.Bag(path) as bag:
        for topic, m, _ in bag.read_messages(topics=["/sim/%s/ground_truth" % agent, "/%s/pose3d" % agent]):
            (truth if topic.endswith("ground_truth") else est).append((m.header.stamp.to_sec(), m.pose.pose.position.z))
    if not truth or not est:
        return None
    tt = [t for t, _ in truth]
    errs = []
    for t, z in est:
        k = min(bisect.bisect_left(tt, t), len(tt) - 1)
        if abs(tt[k] - t) < 0.1:
            errs.append(z - truth[k][1])
    if not errs:
        return None
    return math.sqrt(sum(e * e for e in errs) / len(errs)), errs[-1], max(abs(e) for e in errs)


def to_map(est, start):
    """Odometry poses (in <agent>/odom) into the map frame through the start transform."""
    sx, sy, sth = start
    c, s = math.cos(sth), math.sin(sth)
    return [(t, sx + c * x - s * y, sy + s * x + c * y, wrap(th + sth), vx, vy, vth) for t, x, y, th, vx, vy, vth in est]


def errors(truth, est):
    times = [p[0] for p in truth]
    out = []
    for t, x, y, th, vx, vy, _ in est:
        k = bisect.bisect_left(times, t)
        cands = [i for i in (k - 1, k) if 0 <= i < len(times)]
        if not cands:
            continue
        i = min(cands, key=lambda j: abs(times[j] - t))
        if abs(times[i] - t) > 0.05:
            continue
        g = truth[i]
        out.append((t, math.hypot(x - g[1], y - g[2]), abs(wrap(th - g[3])), math.sqrt(max(vx + vy, 0.0))))
    return out


def path_length(tr):
    return sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(tr, tr[1:]))


class Geo:
    def __init__(self, origin):
        self.lat0, self.lon0, self.alt0 = origin.get("latitude", 47.99), origin.get("longitude", 7.85), origin.get("altitude", 0.0)

    def __call__(self, x, y):
        d = math.hypot(x, y)
        if d == 0.0:
            return self.lat0, self.lon0
        r = Geodesic.WGS84.Direct(self.lat0, self.lon0, math.degrees(math.atan2(x, y)), d)
        return r["lat2"], r["lon2"]


def iso(t):
    return datetime.datetime.fromtimestamp(t, datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%S.%fZ")[:-4] + "Z"


def write_gpx(path, geo, tracks, waypoints):
    with open(path, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<gpx version="1.1" creator="rescue stack demo" '
                'xmlns="http://www.topografix.com/GPX/1/1">\n')
        for name, desc, x, y, t in waypoints:
            lat, lon = geo(x, y)
            f.write('  <wpt lat="%.8f" lon="%.8f"><ele>%.2f</ele>%s<name>%s</name><desc>%s</desc></wpt>\n'
                    % (lat, lon, geo.alt0, "<time>%s</time>" % iso(t) if t else "", escape(name), escape(desc)))
        for name, pts in tracks:
            f.write("  <trk><name>%s</name><trkseg>\n" % escape(name))
            for t, x, y in pts:
                lat, lon = geo(x, y)
                f.write('    <trkpt lat="%.8f" lon="%.8f"><ele>%.2f</ele><time>%s</time></trkpt>\n' % (lat, lon, geo.alt0, iso(t)))
            f.write("  </trkseg></trk>\n")
        f.write("</gpx>\n")


def write_kml(path, geo, tracks, waypoints):
    with open(path, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<kml xmlns="http://www.opengis.net/kml/2.2"><Document>\n'
                "<name>rescue stack demo</name>\n")
        for k, (name, pts) in enumerate(tracks):
            col = COLOURS[k % len(COLOURS)].lstrip("#")
            f.write('<Style id="s%d"><LineStyle><color>ff%s%s%s</color><width>3</width></LineStyle></Style>\n'
                    % (k, col[4:6], col[2:4], col[0:2]))
            coords = " ".join("%.8f,%.8f,%.2f" % (geo(x, y)[1], geo(x, y)[0], geo.alt0) for _, x, y in pts)
            f.write("<Placemark><name>%s</name><styleUrl>#s%d</styleUrl><LineString><tessellate>1</tessellate>"
                    "<coordinates>%s</coordinates></LineString></Placemark>\n" % (escape(name), k, coords))
        for name, desc, x, y, _ in waypoints:
            lat, lon = geo(x, y)
            f.write("<Placemark><name>%s</name><description>%s</description><Point><coordinates>%.8f,%.8f,%.2f"
                    "</coordinates></Point></Placemark>\n" % (escape(name), escape(desc), lon, lat, geo.alt0))
        f.write("</Document></kml>\n")


def decimate(tr, step=1.0):
    """Every step seconds (for GPX/KML)."""
    out, last = [], -1e18
    for p in tr:
        if p[0] - last >= step:
            out.append((p[0], p[1], p[2]))
            last = p[0]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bag", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(os.path.join(a.out, "trajectories"), exist_ok=True)
    with open(a.scenario) as f:
        sc = yaml.safe_load(f)
    agents = {ag["name"]: ag.get("type", "zerg") for ag in sc["agents"]}
    truth, odom, drops, radio, detections, starts, corrected = read_bag(a.bag)
    # Without the simulator's static start transforms (the RFID-SLAM station publishes map -> <agent>/odom), the
    # known entry poses come from the scenario.
    for ag in sc["agents"]:
        if ag["name"] not in starts and "start" in ag:
            st = ag["start"]
            starts[ag["name"]] = (st[0], st[1], st[2] if len(st) > 2 else 0.0)
    if not truth:
        print("demo_report: the bag %s has no ground truth" % a.bag, file=sys.stderr)
        return 1
    geo = Geo(sc.get("geo_origin", {}))
    t0 = min(tr[0][0] for tr in truth.values())

    # Trajectories to CSV.
    est_map = {}
    for name, tr in truth.items():
        with open(os.path.join(a.out, "trajectories", name + "_ground_truth.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["t_s", "x_m", "y_m", "yaw_rad"])
            w.writerows([(round(t - t0, 3), round(x, 4), round(y, 4), round(th, 5)) for t, x, y, th in tr])
    for name, est in odom.items():
        agent = name.split(" ")[0]
        if agent not in starts:
            continue
        est_map[name] = to_map(est, starts[agent])
        fname = agent + ("_wheel_odometry.csv" if name != agent else "_odometry.csv")
        with open(os.path.join(a.out, "trajectories", fname), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["t_s", "x_m", "y_m", "yaw_rad", "var_x_m2", "var_y_m2", "var_yaw_rad2"])
            w.writerows([(round(t - t0, 3), round(x, 4), round(y, 4), round(th, 5), "%.3g" % vx, "%.3g" % vy, "%.3g" % vth)
                         for t, x, y, th, vx, vy, vth in est_map[name]])

    # Error table.
    rows, err_series = [], {}
    estimators = {"zerg": "slip-sensitive wheel odometry + IMU yaw, scan matching (Hokuyo, 4 m)",
                  "lurker": "visual odometry (side camera, KLT, tile coding) + IMU yaw",
                  "pedestrian": "PDR: steps x 0.7 m along the compass heading"}
    names = []
    for n in agents:
        names.append(n)
        if n + " (wheel odometry alone)" in est_map:
            names.append(n + " (wheel odometry alone)")
    for name in names:
        agent = name.split(" ")[0]
        tr = truth.get(agent, [])
        dist = path_length(tr)
        e = errors(tr, est_map[name]) if name in est_map else []
        err_series[name] = e
        if e:
            pos = np.array([x[1] for x in e])
            ang = np.array([x[2] for x in e])
            inside = np.mean([x[1] <= 2.0 * max(x[3], 1e-9) for x in e])
            estimator = estimators.get(agents[agent], "odometry") if name == agent else "baseline: slip-sensitive wheel odometry alone"
            rows.append({"agent": agent, "type": agents[agent], "estimator": estimator,
                         "distance_m": dist, "ate_rms_m": float(np.sqrt(np.mean(pos ** 2))), "max_m": float(pos.max()),
                         "final_m": float(pos[-1]), "final_pct_of_distance": float(100.0 * pos[-1] / max(dist, 1e-9)),
                         "yaw_rms_deg": float(np.degrees(np.sqrt(np.mean(ang ** 2)))), "within_2sigma": float(inside)})
        else:
            rows.append({"agent": agent, "type": agents[agent], "estimator": "none yet", "distance_m": dist})

    # RFID-SLAM: the station's corrected trajectories against ground truth, beside the uncorrected odometry.
    rfid_rows = []
    for name in agents:
        if name not in corrected or name not in est_map or not truth.get(name):
            continue
        before = errors(truth[name], est_map[name])
        after = errors(truth[name], [(t, x, y, th, 0.0, 0.0, 0.0) for t, x, y, th in corrected[name]])
        if not before or not after:
            continue
        # Over the same span: the corrected path ends at the station's last update.
        t_end = after[-1][0]
        before = [e for e in before if e[0] <= t_end]
        rb = float(np.sqrt(np.mean([e[1] ** 2 for e in before])))
        ra = float(np.sqrt(np.mean([e[1] ** 2 for e in after])))
        rfid_rows.append({"agent": name, "type": agents[name], "before_rms_m": rb, "after_rms_m": ra,
                          "before_sq": [e[1] ** 2 for e in before], "after_sq": [e[1] ** 2 for e in after],
                          "tags_read": len(detections.get(name, ()))})

    # Radio: fraction of the radio samples in which each agent had a link to the station.
    connected = {}
    for _, links in radio:
        for x, y, ok in links:
            for n in (x, y):
                if "station" in (x, y) and n != "station":
                    connected.setdefault(n, []).append(ok)
    # Plots.
    yml = os.path.join(os.path.dirname(a.scenario), sc["map"])
    with open(yml) as f:
        mp = yaml.safe_load(f)
    img = plt.imread(os.path.join(os.path.dirname(yml), mp["image"]))
    res, (ox, oy) = mp["resolution"], mp["origin"][:2]
    extent = [ox, ox + img.shape[1] * res, oy, oy + img.shape[0] * res]
    fig, ax = plt.subplots(figsize=(12, 10))
    ax.imshow(img, cmap="gray", extent=extent, origin="upper", vmin=0, vmax=1)
    for k, name in enumerate(agents):
        col = COLOURS[k % len(COLOURS)]
        tr = truth.get(name, [])
        if tr:
            ax.plot([p[1] for p in tr], [p[2] for p in tr], "-", color=col, lw=2, label=name + " ground truth")
        if name in est_map:
            e = est_map[name]
            ax.plot([p[1] for p in e], [p[2] for p in e], "--", color=col, lw=1.2, label=name + " odometry")
    for _, agent, uid, x, y in drops:
        ax.plot(x, y, "o", ms=5, mfc="none", mec="#00bcd4")
    for tg in sc.get("tags", []):
        ax.plot(tg["x"], tg["y"], "s", ms=6, mfc="none", mec="#00bcd4")
    for v in sc.get("victims", []):
        ax.plot(v["x"], v["y"], "*", ms=16, color="red")
        ax.annotate("victim %d" % v.get("id", 0), (v["x"], v["y"]), textcoords="offset points", xytext=(6, 6), color="red")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    ax.set_title("%s: trajectories (solid: ground truth, dashed: odometry); squares: pre-placed tags, circles: dropped tags"
                 % sc.get("name", ""), fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "map_trajectories.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(10, 4))
    for k, name in enumerate(agents):
        e = err_series.get(name)
        if e:
            ax.plot([x[0] - t0 for x in e], [x[1] for x in e], color=COLOURS[k % len(COLOURS)], label=name + " position error")
            ax.plot([x[0] - t0 for x in e], [2 * x[3] for x in e], ":", color=COLOURS[k % len(COLOURS)], label=name + " 2 sigma")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("m")
    ax.set_title("Odometry error against ground truth, and the estimator's own 2-sigma bound")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "odometry_error.png"), dpi=110)
    plt.close(fig)

    # GPX and KML.
    tracks = [(n + " ground truth", decimate(tr)) for n, tr in truth.items()]
    tracks += [(n + " odometry", decimate(e)) for n, e in est_map.items()]
    wpts = [("victim %d" % v.get("id", 0), "victim (temperature %.1f C)" % v.get("temperature", 36.5), v["x"], v["y"], None)
            for v in sc.get("victims", [])]
    wpts += [("tag " + uid, "dropped by " + agent, x, y, t) for t, agent, uid, x, y in drops]
    wpts += [("tag " + tg["uid"], "pre-placed", tg["x"], tg["y"], None) for tg in sc.get("tags", [])]
    write_gpx(os.path.join(a.out, "trajectories.gpx"), geo, tracks, wpts)
    write_kml(os.path.join(a.out, "trajectories.kml"), geo, tracks, wpts)

    summary = {"scenario": sc.get("name"), "sim_seconds": max(tr[-1][0] for tr in truth.values()) - t0,
               "agents": rows, "rfid_slam": [{k: v for k, v in r.items() if not k.endswith("_sq")} for r in rfid_rows],
               "tags_dropped": len(drops), "tags_preplaced": len(sc.get("tags", [])),
               "radio_connected_fraction": {n: float(np.mean(v)) for n, v in connected.items()}}
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)

    # report.md
    L = []
    L.append("# Demo mission report: %s\n" % sc.get("name", ""))
    L.append("Scenario `%s`, seed %s, %.0f s of simulated time, %d agents, map `%s`. Generated by `scripts/demo_report.py` "
             "from `demo.bag`; every number below is computed from the recorded run.\n"
             % (os.path.basename(a.scenario), sc.get("seed"), summary["sim_seconds"], len(agents), sc["map"]))
    L.append("![trajectories](map_trajectories.png)\n")
    L.append("## Agents\n")
    L.append("| agent | type | distance (m) | tags dropped | distinct tags read | radio link to the command post |")
    L.append("|---|---|---:|---:|---:|---:|")
    for name in agents:
        nd = sum(1 for d in drops if d[1] == name)
        frac = summary["radio_connected_fraction"].get(name)
        L.append("| %s | %s | %.1f | %d | %d | %s |" % (name, agents[name], path_length(truth.get(name, [])), nd,
                                                     len(detections.get(name, ())), "%.0f %%" % (100 * frac) if frac is not None else "-"))
    L.append("\n## Pose tracking error against ground truth\n")
    L.append("Absolute trajectory error of each agent's estimate in the map frame (known start pose, no alignment).")
    L.append("`within 2σ`: fraction of samples whose position error lies inside twice the estimator's own standard "
             "deviation (calibration of the covariance).\n")
    L.append("| agent | estimator | ATE RMS (m) | max (m) | final (m) | final / distance | yaw RMS (°) | within 2σ |")
    L.append("|---|---|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        if "ate_rms_m" in r:
            L.append("| %s | %s | %.3f | %.3f | %.3f | %.2f %% | %.2f | %.0f %% |" % (r["agent"], r["estimator"], r["ate_rms_m"], r["max_m"],
                     r["final_m"], r["final_pct_of_distance"], r["yaw_rms_deg"], 100 * r["within_2sigma"]))
        else:
            L.append("| %s | %s | - | - | - | - | - | - |" % (r["agent"], r["estimator"]))
    L.append("\nZergs: the wheel odometry detects slip (decision tree over wheel-speed differences, thesis 3.3) and takes "
             "the slowest wheel then; the scan matcher (thesis 3.2.2) corrects it against a local map of recent laser "
             "scans. The baseline rows integrate the same wheel odometry without the scan matcher. The IMU yaw jumps "
             "where the scenario's magnetic zones bias the compass, which the scan matcher must absorb. Lurker: visual "
             "odometry classifies each side-camera frame as forward, backward or none and takes the distance from the "
             "relay speed (thesis 3.4), so it turns on the spot without moving and misses speed changes. PDR uses the "
             "default step length (no GNSS indoors to calibrate it) and the compass, which the magnetic zones bias.\n")
    L.append("![odometry error](odometry_error.png)\n")
    drivers, emulated = driver_status(a.bag)
    if drivers:
        L.append("## Device drivers\n")
        L.append("The robots' sensors came %s the real drivers (rescue_drivers nodelets: SCIP 2.0, Xbus, the MCU and RFID "
                 "reader protocols over serial lines). Counts from each driver's last diagnostics:\n"
                 % ("through their device emulators (pseudo-terminals fed by the simulator) and" if emulated else "through"))
        L.append("| robot | scans | IMU samples | MCU frames | tag reads | tag memory reads / writes | frames dropped (corrupt) | "
                 "samples lost in transit | MCU watchdog trips | reconnections |")
        L.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        def num(d, k):
            try:
                return int(float(d.get(k, 0)))
            except ValueError:
                return 0
        for agent in sorted(drivers):
            d = drivers[agent]
            h = [d[n] for n in ("hokuyo", "hokuyo_tilt") if n in d]
            x, m, r = d.get("xsens", {}), d.get("mcu", {}), d.get("rfid_reader", {})
            dropped = (sum(num(v, "replies dropped: bad checksum") + num(v, "replies dropped: malformed") for v in h) +
                       num(x, "frames dropped: bad checksum") + num(m, "frames dropped: bad CRC") + num(m, "frames dropped: bad length") +
                       num(r, "replies dropped: bad CRC"))
            lost = num(x, "samples lost (packet counter gaps)") + num(m, "sensor frames lost (sequence gaps)")
            reconnect = sum(num(v, "connections lost") for v in list(d.values()))
            summary.setdefault("drivers", {})[agent] = {"frames_dropped": dropped, "watchdog_trips": num(m, "watchdog trips")}
            L.append("| %s | %d | %d | %d | %d | %d / %d | %d | %d | %d | %d |" % (
                agent, sum(num(v, "scans published") for v in h), num(x, "samples published"), num(m, "sensor frames"),
                num(r, "tag reads"), num(r, "memory reads"), num(r, "memory writes"), dropped, lost, num(m, "watchdog trips"), reconnect))
        L.append("\nCorrupt frames are dropped by their checksums and counted, never published; samples lost in transit are "
                 "gaps in the devices' sequence counters (a pseudo-terminal whose reader is late drops bytes, as a serial "
                 "line does); a watchdog trip means no drive command reached the MCU for 300 ms (in the demo: when the "
                 "loaded machine holds up the driver's process) and the MCU stopped the motors until the driver re-armed "
                 "them; reconnections: a driver's data timeout is wall time (0.5 s; "
                 "the Hokuyo's 1 s), so a simulator that stalls (before it starts, after it ends, and when the loaded "
                 "machine holds it up) looks like a silent device, which the driver reopens.\n")
    L.append("## RFID-SLAM: trajectories corrected at the station\n")
    if rfid_rows:
        L.append("Every agent's RFID edges (displacement between consecutive tag reads, from its pose tracking) joined "
                 "at the station into one graph, loop edges wherever two reads hit the same tag (eq 4.46), optimised "
                 "(sparse Gauss-Newton on CHOLMOD), and each trajectory bent onto its corrected reads (eq 4.45, "
                 "arc-length weights). Position RMS error against ground truth (cf. thesis Table 4.1):\n")
        L.append("| agent | type | tags read | odometry RMS (m) | RFID-SLAM RMS (m) | change |")
        L.append("|---|---|---:|---:|---:|---:|")
        for r in rfid_rows:
            L.append("| %s | %s | %d | %.3f | %.3f | %+.0f %% |" % (r["agent"], r["type"], r["tags_read"], r["before_rms_m"],
                     r["after_rms_m"], 100.0 * (r["after_rms_m"] - r["before_rms_m"]) / max(r["before_rms_m"], 1e-9)))
        for label, sel in (("robots", [r for r in rfid_rows if r["type"] != "pedestrian"]),
                           ("responders", [r for r in rfid_rows if r["type"] == "pedestrian"]), ("all agents", rfid_rows)):
            if sel:
                b = math.sqrt(np.mean([x for r in sel for x in r["before_sq"]]))
                c = math.sqrt(np.mean([x for r in sel for x in r["after_sq"]]))
                L.append("| **%s jointly** | | | %.3f | %.3f | %+.0f %% |" % (label, b, c, 100.0 * (c - b) / max(b, 1e-9)))
        L.append("")
    else:
        L.append("The station published no corrected trajectory in this run.\n")
    L.append("## Maps\n")
    maps = os.path.join(a.out, "maps")
    def have(name):
        return os.path.exists(os.path.join(maps, name))
    if have("global_grid.png"):
        L.append("Global occupancy grid at the station: every robot's laser scans (keyframes every 0.3 m), rendered "
                 "with log-odds (eq 5.2) along the trajectories corrected by RFID-SLAM (`maps/global_grid.pgm` + "
                 "`.yaml` load in map_server):\n")
        L.append("![global grid](maps/global_grid.png)\n")
    else:
        L.append("The station's global grid wrote no image in this run.\n")
    if have("lurker1_elevation_height.png"):
        L.append("The Lurker's elevation map from its 35-degree tilted laser (thesis 5.3, Fig. 5.6 pattern; the local "
                 "15 m map rolling with the robot, in its odometry frame): height (blue -0.05 m to red 0.40 m), "
                 "smoothed, and standard deviation (black 0 to white 0.10 m); then the global elevation map, patches "
                 "anchored at the Lurker's tag reads and re-placed along its corrected trajectory:\n")
        imgs = ["lurker1_elevation_height.png", "lurker1_elevation_height_smoothed.png", "lurker1_elevation_sigma.png",
                "lurker1_elevation_global_height.png"]
        L.append(" ".join("![%s](maps/%s)" % (i.replace(".png", ""), i) for i in imgs if have(i)) + "\n")
        he = height_errors(a.bag, "lurker1")
        if he:
            L.append("The Lurker's height from its 3D pose tracker (IMU pitch, visual odometry distance, corrected by "
                     "the map under it) against the true ground height: RMS %.3f m, largest %.3f m, %+.3f m at the "
                     "end.%s\n" % (he[0], he[2], he[1],
                     " A height error left after the stairs (where the distance from visual odometry is least "
                     "reliable) is not observable from the map afterwards: the ground ahead is measured from the same "
                     "height." if abs(he[1]) > 0.1 else ""))
            summary["lurker1_height_rms_m"] = he[0]
        L.append("Accuracy against the simulator's height field: `bench/elevation_accuracy`; speed against OctoMap: "
                 "`bench/elevation_vs_octomap` (README of rescue_mapping).\n")
    if have("intel_corrected.png"):
        L.append("A real building for comparison: the Intel Research Lab's corrected laser log (Radish; "
                 "`../shared/data`, not in a user's clone) rendered by the same occupancy grid (`render_laser_log`):\n")
        L.append("![Intel lab](maps/intel_corrected.png)\n")
    if have("lurker1_octomap.bt"):
        L.append("OctoMap of the Lurker's tilted-laser sweeps: `maps/lurker1_octomap.bt` (%.1f MiB; open with "
                 "octovis).\n" % (os.path.getsize(os.path.join(maps, "lurker1_octomap.bt")) / 2**20))
    L.append("## Files\n")
    L.append("- `trajectories/*.csv`: ground truth and estimates per agent (t, x, y, yaw; estimates with variances)")
    L.append("- `trajectories.gpx` (GPX 1.1) and `trajectories.kml` (Google Earth): tracks, tags and victims in WGS84 "
             "around %.5f, %.5f" % (geo.lat0, geo.lon0))
    L.append("- `summary.json`: the figures of this report")
    L.append("- `demo.bag`: the recorded run (all topics but images), replayable with `rosbag play --clock`\n")
    L.append("## Not in this run yet\n")
    L.append("Components still to come and so absent here: exploration, victim detection and the operator GUIs.")
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    with open(os.path.join(a.out, "summary.json"), "w") as f:  # again, with the figures added while writing
        json.dump(summary, f, indent=2)
    print("demo_report: wrote %s" % os.path.join(a.out, "report.md"))
    for r in rows:
        if "ate_rms_m" in r:
            print("  %-11s ATE RMS %.3f m over %.1f m" % (r["agent"], r["ate_rms_m"], r["distance_m"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
