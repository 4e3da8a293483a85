"""report.md: the run's figures in prose and tables. Every configuration value the text names (watchdog, timeouts,
keyframe spacing, map size, laser tilt, the station's optimiser) is read from what the run used: the parameters
dumped during the run, the drivers' diagnostics and the bag's static transforms; where one is missing the text says
so instead of a typed-in number."""
import math
import os

import numpy as np

from . import command_post, link_delivery, map_quality, metrics, readers
from .metrics import rms

ESTIMATORS = {"zerg": "slip-sensitive wheel odometry + IMU yaw, scan matching (Hokuyo, 4 m)",
              "lurker": "visual odometry (side camera, KLT, tile coding) + IMU yaw",
              "pedestrian": "PDR: steps x 0.7 m along the compass heading"}


class Facts:
    """Configuration values of the run, each with its source; `None` when the run did not record it."""

    def __init__(self, params, drivers, tilts):
        robot = sorted(drivers)[0] if drivers else None
        mcu = drivers.get(robot, {}).get("mcu", {}) if robot else {}
        self.watchdog_ms = _number(mcu.get("watchdog (ms)"))
        p = params.get

        def any_agent(node, key):  # the first robot's that has it: the robots share their driver configs
            return params.first(["/%s/%s/%s" % (a, node, key) for a in sorted(drivers)])
        self.mcu_data_timeout = any_agent("mcu", "data_timeout")
        self.xsens_data_timeout = any_agent("xsens", "data_timeout")
        self.hokuyo_scan_timeout = any_agent("hokuyo", "scan_timeout")
        self.emulated_clock = any_agent("mcu", "device_clock_is_ros_time")
        self.keyframe_distance = p("/station/global_grid/keyframe_distance")
        self.optimizer = p("/station/rfid_slam_station/optimizer")
        cells, cell = p("/lurker1/elevation_mapper/cells"), p("/lurker1/elevation_mapper/cell_size")
        self.elevation_size_m = cells * cell if cells and cell else None
        self.height_min = p("/lurker1/elevation_mapper/image_height_min")
        self.height_max = p("/lurker1/elevation_mapper/image_height_max")
        self.tilt_deg = math.degrees(tilts["lurker1"]) if "lurker1" in tilts else None
        self.pace = p("/sim/simulator/pace")

    def optimiser_text(self):
        return {"lm": "Levenberg-Marquardt (Gauss-Newton steps, damped once a step fails to decrease chi2)",
                "gn": "Gauss-Newton"}.get(self.optimizer, "the station's default optimiser (its parameter was not recorded)")


def _number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def _fmt(v, unit, fmt="%g"):
    return (fmt % v) + " " + unit if v is not None else "(not recorded)"


def agents_table(L, agents, run, summary):
    from .metrics import path_length
    L.append("## Agents\n")
    L.append("| agent | type | distance (m) | tags dropped | distinct tags read | radio link to the command post |")
    L.append("|---|---|---:|---:|---:|---:|")
    for name, kind in agents.items():
        frac = summary["radio_connected_fraction"].get(name)
        L.append("| %s | %s | %.1f | %d | %d | %s |" % (
            name, kind, path_length(run.truth.get(name, [])), sum(1 for d in run.drops if d[1] == name),
            len(run.detections.get(name, ())), "%.0f %%" % (100 * frac) if frac is not None else "-"))


def tracking_table(L, rows):
    L.append("\n## Pose tracking error against ground truth\n")
    L.append("Absolute trajectory error (APE, evo) of each agent's estimate in the map frame (known start pose, no "
             "alignment); RPE: relative position error per metre travelled (evo, delta 1 m). `within 2σ`: fraction of "
             "samples whose position error lies inside twice the estimator's own standard deviation (calibration of "
             "the covariance). The same figures from the exported files: `evo_ape tum trajectories/<agent>_ground_truth.tum "
             "trajectories/<agent>_odometry.tum`.\n")
    L.append("| agent | estimator | ATE RMS (m) | max (m) | final (m) | final / distance | RPE (m/m) | yaw RMS (°) | within 2σ |")
    L.append("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        if "ate_rms_m" in r:
            w = r.get("within_2sigma")
            L.append("| %s | %s | %.3f | %.3f | %.3f | %.2f %% | %.3f | %.2f | %s |" % (
                r["agent"], r["estimator"], r["ate_rms_m"], r["max_m"], r["final_m"], r["final_pct_of_distance"],
                r["rpe_rms_m_per_m"], r["yaw_rms_deg"], "%.0f %%" % (100 * w) if w is not None else "-"))
        else:
            L.append("| %s | %s | - | - | - | - | - | - | - |" % (r["agent"], r["estimator"]))
    L.append("\nZergs: the wheel odometry detects slip (decision tree over wheel-speed differences, thesis 3.3) and takes "
             "the slowest wheel then; the scan matcher (thesis 3.2.2) corrects it against a local map of recent laser "
             "scans. The baseline rows integrate the same wheel odometry without the scan matcher. The IMU yaw jumps "
             "where the scenario's magnetic zones bias the compass, which the scan matcher must absorb. Lurker: visual "
             "odometry classifies each side-camera frame as forward, backward or none and takes the distance from the "
             "relay speed (thesis 3.4), so it turns on the spot without moving and misses speed changes. PDR uses the "
             "default step length (no GNSS indoors to calibrate it) and the compass, which the magnetic zones bias.\n")
    L.append("![odometry error](odometry_error.png)\n")


def _num(d, k):
    try:
        return int(float(d.get(k, 0)))
    except ValueError:
        return 0


def drivers_section(L, drivers, emulated, facts, summary):
    if not drivers:
        return
    L.append("## Device drivers\n")
    L.append("The robots' sensors came %s the real drivers (rescue_drivers nodelets: SCIP 2.0, Xbus, the MCU and RFID "
             "reader protocols over serial lines). Counts from each driver's last diagnostics:\n"
             % ("through their device emulators (pseudo-terminals fed by the simulator) and" if emulated else "through"))
    L.append("| robot | scans | IMU samples | MCU frames | tag reads | tag memory reads / writes | frames dropped (corrupt) | "
             "samples lost in transit | MCU watchdog trips | reconnections |")
    L.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for agent in sorted(drivers):
        d = drivers[agent]
        h = [d[n] for n in ("hokuyo", "hokuyo_tilt") if n in d]
        x, m, r = d.get("xsens", {}), d.get("mcu", {}), d.get("rfid_reader", {})
        dropped = (sum(_num(v, "replies dropped: bad checksum") + _num(v, "replies dropped: malformed") for v in h) +
                   _num(x, "frames dropped: bad checksum") + _num(m, "frames dropped: bad CRC") + _num(m, "frames dropped: bad length") +
                   _num(r, "replies dropped: bad CRC"))
        lost = _num(x, "samples lost (packet counter gaps)") + _num(m, "sensor frames lost (sequence gaps)")
        reconnect = sum(_num(v, "connections lost") for v in d.values())
        summary.setdefault("drivers", {})[agent] = {"frames_dropped": dropped, "watchdog_trips": _num(m, "watchdog trips"),
                                                    "reconnections": reconnect}
        L.append("| %s | %d | %d | %d | %d | %d / %d | %d | %d | %d | %d |" % (
            agent, sum(_num(v, "scans published") for v in h), _num(x, "samples published"), _num(m, "sensor frames"),
            _num(r, "tag reads"), _num(r, "memory reads"), _num(r, "memory writes"), dropped, lost, _num(m, "watchdog trips"), reconnect))
    clock = ("the simulation clock (the devices are emulated and stamp with it), so a paced simulator that waits for "
             "the stack is not a silent device" if facts.emulated_clock else "wall time")
    L.append("\nCorrupt frames are dropped by their checksums and counted, never published; samples lost in transit are "
             "gaps in the devices' sequence counters (a pseudo-terminal whose reader is late drops bytes, as a serial "
             "line does); a watchdog trip means no drive command reached the MCU for %s (its watchdog, from the MCU's "
             "handshake) once driving had begun, and the MCU stopped the motors until the driver re-armed them. "
             "Reconnections: a driver reopens a device that stays silent longer than its data timeout (MCU %s, Xsens %s, "
             "Hokuyo %s), counted on %s.\n" % (
                 _fmt(facts.watchdog_ms, "ms", "%.0f"), _fmt(facts.mcu_data_timeout, "s"), _fmt(facts.xsens_data_timeout, "s"),
                 _fmt(facts.hokuyo_scan_timeout, "s"), clock))


LEVELS = {0: "ok", 1: "warning", 2: "error", 3: "stale"}


def bringup_section(L, bringup, t0, t_end, summary):
    """The agents' robot descriptions and bring-up checks (issue 21): per agent, when all it needs was first there
    and what its last check during the mission (stamped before t_end, when the simulator stops) found."""
    if not bringup:
        return
    L.append("## Robot descriptions and bring-up\n")
    L.append("Every agent's sensor frames (`<agent>/base_link -> laser, imu, cameras, rfid_antenna, ...`) came from its "
             "URDF (`rescue_description`) through its `robot_state_publisher`, the Lurker's laser tilt and flippers from "
             "its `joint_states`; the simulator placed the sensors it simulated from the same URDFs and broadcast none "
             "of these transforms. Each robot launch file ran the bring-up check (`rescue_launch/bringup_check`: every "
             "frame, topic, service and joint the agent's nodes need, `launch/config/bringup/<role>.yaml`), whose "
             "reports on `/diagnostics` say:\n")
    L.append("| agent | checks during the mission | all present from (s) | checks not all present after that | "
             "last check | not ok at the last check |")
    L.append("|---|---:|---:|---:|---|---|")
    for agent in sorted(bringup):
        during = [c for c in bringup[agent] if c[0] < t_end - 1.0]
        if not during:
            continue
        first = next((c[0] for c in during if c[1] == 0), None)
        relapses = sum(1 for c in during if first is not None and c[0] > first and c[1] >= 2)
        stamp, level, message, not_ok = during[-1]
        missing = ", ".join("%s (%s)" % (k, v.split(" ")[0]) for k, v in sorted(not_ok.items())) or "—"
        L.append("| %s | %d | %s | %d | %s: %s | %s |" % (
            agent, len(during), "%.1f" % (first - t0) if first is not None else "never", relapses,
            LEVELS.get(level, "?"), message, missing))
        summary.setdefault("bringup", {})[agent] = {
            "checks": len(during), "first_ok_s": None if first is None else round(first - t0, 1),
            "relapses": relapses, "last_level": level}
    L.append("\nA check whose window fell before the agent's nodes were up reports them missing; what counts is when "
             "each agent first had all it needs, and that it did not lose it later (relapses: later checks with an "
             "error). Optional topics (front cameras) only warn. Checks after the scenario ended are left out: the "
             "simulator's topics stop with it.\n")


def rfid_section(L, rfid_rows, facts):
    L.append("## RFID-SLAM: trajectories corrected at the station\n")
    if not rfid_rows:
        L.append("The station published no corrected trajectory in this run.\n")
        return
    L.append("Every agent's RFID edges (displacement between consecutive tag reads, from its pose tracking) joined at "
             "the station into one graph, loop edges wherever two reads hit the same tag (eq 4.46), optimised by %s on "
             "CHOLMOD's sparse Cholesky, and each trajectory bent onto its corrected reads (eq 4.45, arc-length "
             "weights). Position RMS error against ground truth (cf. thesis Table 4.1):\n" % facts.optimiser_text())
    L.append("| agent | type | tags read | odometry RMS (m) | RFID-SLAM RMS (m) | change |")
    L.append("|---|---|---:|---:|---:|---:|")
    for r in rfid_rows:
        L.append("| %s | %s | %d | %.3f | %.3f | %+.0f %% |" % (r["agent"], r["type"], r["tags_read"], r["before_rms_m"],
                 r["after_rms_m"], 100.0 * (r["after_rms_m"] - r["before_rms_m"]) / max(r["before_rms_m"], 1e-9)))
    for label, sel in (("robots", [r for r in rfid_rows if r["type"] != "pedestrian"]),
                       ("responders", [r for r in rfid_rows if r["type"] == "pedestrian"]), ("all agents", rfid_rows)):
        if sel:
            b = rms(np.concatenate([r["before"] for r in sel]))
            c = rms(np.concatenate([r["after"] for r in sel]))
            L.append("| **%s jointly** | | | %.3f | %.3f | %+.0f %% |" % (label, b, c, 100.0 * (c - b) / max(b, 1e-9)))
    L.append("")


def victim_matches(scenario, victims, t0, match_distance=1.5):
    """Each true victim with the registry victim nearest to it (after correction) within match_distance, and the
    registry victims that match none (false alarms, with the nearest fake of the scenario)."""
    found, used = [], set()
    for tv in scenario.get("victims", []):
        best, best_d = None, match_distance
        for v in victims:
            d = math.hypot(v["corrected"][0] - tv["x"], v["corrected"][1] - tv["y"])
            if d <= best_d and v["id"] not in used:
                best, best_d = v, d
        if best:
            used.add(best["id"])
        found.append((tv, best))
    false = []
    for v in victims:
        if v["id"] in used:
            continue
        near = min(scenario.get("fakes", []), default=None,
                   key=lambda f: math.hypot(f["x"] - v["corrected"][0], f["y"] - v["corrected"][1]))
        false.append((v, near))
    return found, false


def victims_section(L, out, scenario, run, t0, summary):
    import cv2  # Debian's python3-opencv, for the crops
    L.append("## Victims\n")
    victims = run.victims
    found, false = victim_matches(scenario, victims, t0)
    d = os.path.join(out, "victims")
    os.makedirs(d, exist_ok=True)

    def crops(v, prefix):
        names = []
        for kind in ("color", "thermal"):
            if v.get(kind) is not None:
                name = "victims/%s_%d_%s.png" % (prefix, v["id"], kind)
                cv2.imwrite(os.path.join(out, name), v[kind])
                names.append("![%s](%s)" % (kind, name))
        return " ".join(names)

    L.append("The robots' evidence extractors (skin, heat, motion and faces in the colour and thermal images, placed on "
             "the laser scan) feed their MRF detectors (`rescue_victim/config/victim_model.yaml`); the station's registry "
             "clusters all detections into victims and attaches each to its robot's trajectory as RFID-SLAM corrects it "
             "(the corrected pose at the detection plus the victim's offset in the robot's frame; until a corrected path "
             "covers the detection, the tag the robot read last). Position errors against the scenario's victims: "
             "*before* is the robot's odometry alone at the detection, *after* the corrected placement. The robot's own "
             "position error at the first detection, before and after, separates what RFID-SLAM corrects from what the "
             "detector's placement on the laser scan adds.\n")
    if not victims:
        L.append("The registry listed no victim in this run.\n")
    L.append("| true victim | cues | found | by | first seen (s) | confidence | error before (m) | error after (m) "
             "| robot's error at it, before / after (m) | crops |")
    L.append("|---|---|---|---|---:|---:|---:|---:|---:|---|")
    before, after = [], []

    def robot_errors(agent, t):
        truth = run.truth.get(agent, [])
        odom = metrics.to_map(run.odom.get(agent, []), run.starts[agent]) if agent in run.starts else []
        true_p = metrics.position_at(truth, t)
        if true_p is None:
            return "n/a"
        out = []
        for est in (odom, run.corrected.get(agent, [])):
            p = metrics.position_at(est, t)
            out.append("%.2f" % math.hypot(p[0] - true_p[0], p[1] - true_p[1]) if p else "n/a")
        return " / ".join(out)
    for tv, v in found:
        cues = "+".join(k for k in ("skin", "face", "motion") if tv.get(k, True)) or "heat only"
        if v is None:
            L.append("| %d at (%.1f, %.1f) | %s | **no** | | | | | | | |" % (tv.get("id", 0), tv["x"], tv["y"], cues))
            continue
        eb = math.hypot(v["position"][0] - tv["x"], v["position"][1] - tv["y"])
        ea = math.hypot(v["corrected"][0] - tv["x"], v["corrected"][1] - tv["y"])
        before.append(eb)
        after.append(ea)
        L.append("| %d at (%.1f, %.1f) | %s | yes (#%d, %d detections) | %s | %.0f | %.2f | %.2f | %.2f | %s | %s |" % (
            tv.get("id", 0), tv["x"], tv["y"], cues, v["id"], v["detections"], ", ".join(v["agents"]),
            v["first_seen"] - t0, v["confidence"], eb, ea, robot_errors(v["agents"][0], v["first_seen"]),
            crops(v, "victim")))
    L.append("")
    if false:
        L.append("False alarms (registry victims with no true victim within 1.5 m):\n")
        L.append("| registry id | at (m) | by | confidence | nearest fake | crops |")
        L.append("|---|---|---|---:|---|---|")
        for v, near in false:
            fake = "%s at %.1f m" % (near.get("type", "heat"), math.hypot(near["x"] - v["corrected"][0],
                                                                          near["y"] - v["corrected"][1])) if near else "none"
            L.append("| #%d | (%.1f, %.1f) | %s | %.2f | %s | %s |" % (v["id"], v["corrected"][0], v["corrected"][1],
                     ", ".join(v["agents"]), v["confidence"], fake, crops(v, "false_alarm")))
        L.append("")
    else:
        L.append("No false alarm.\n")
    summary["victims"] = {"true": len(found), "found": sum(1 for _, v in found if v), "false_alarms": len(false),
                          "mean_error_before_m": float(np.mean(before)) if before else None,
                          "mean_error_after_m": float(np.mean(after)) if after else None}


def inside(point, polygon):
    """Even-odd rule (as rescue_mapping's insidePolygon)."""
    x, y = point
    c = False
    for (x1, y1), (x2, y2) in zip(polygon, polygon[-1:] + polygon[:-1]):
        if (y1 > y) != (y2 > y) and x < (x2 - x1) * (y - y1) / (y2 - y1) + x1:
            c = not c
    return c


def time_inside(truth, polygon, t_from):
    """Seconds of a ground-truth track (t, x, y, ...) inside a polygon from t_from on."""
    total = 0.0
    for a, b in zip(truth, truth[1:]):
        if a[0] >= t_from and inside(a[1:3], polygon) and inside(b[1:3], polygon):
            total += b[0] - a[0]
    return total


def annotations_section(L, run, robots, t0, summary, grace=5.0):
    """The operators' map annotations and whether the robots kept out of the blocked ones once marked (after a
    grace period for a robot inside at the time)."""
    if not run.annotations:
        return
    L.append("### Operators' map annotations\n")
    L.append("Areas marked on the station's map (rescue_mapping/MapAnnotations; in the demo by "
             "`launch/config/demo_operator_marks.yaml`, as an operator does with rviz's *Edit map* tool); every robot's "
             "local grid burns them into the costmap its explorer plans on. Time each robot's true position spent "
             "inside, before the mark and from %g s after it:\n" % grace)
    L.append("| id | type | label | marked at (s) | " + " | ".join("%s before / after (s)" % r for r in robots) + " |")
    L.append("|---|---|---|---:|" + "---:|" * len(robots))
    rows = []
    for a in run.annotations:
        cells = []
        for r in robots:
            truth = run.truth.get(r, [])
            before = time_inside([p for p in truth if p[0] < a["t"]], a["polygon"], -1e300)
            after = time_inside(truth, a["polygon"], a["t"] + grace)
            cells.append("%.1f / %.1f" % (before, after))
            rows.append(dict(id=a["id"], type=a["type"], robot=r, before_s=before, after_s=after))
        L.append("| %d | %s | %s | %.0f | %s |" % (a["id"], a["type"], a["label"], a["t"] - t0, " | ".join(cells)))
    L.append("")
    summary["annotations"] = rows


def laser_hits(run):
    """Where the robots' kept scans ended, at their true poses (metrics.laser_hits), or None without scans."""
    pts = [metrics.laser_hits(run.truth[r], scans, run.laser_mounts.get(r, (0.0, 0.0, 0.0)))
           for r, scans in getattr(run, "scans", {}).items() if run.truth.get(r)]
    return np.concatenate(pts) if pts else None


def truth_map_yaml(ctx):
    """The scenario's true building map (its YAML path), or None."""
    m = ctx["scenario"].get("map")
    if not m:
        return None
    path = m if os.path.isabs(m) else os.path.join(os.path.dirname(os.path.abspath(ctx["scenario_path"])), m)
    return path if os.path.exists(path) else None


def map_quality_table(L, maps, truth_yaml, summary, unknown_is_free=False, hits=None):
    """Precision and recall of the global grid's occupied cells against the true map (map_quality), with laser loop
    closure (global_grid) and without it (global_grid_without_loops, when the station wrote one)."""
    grids = [("with laser loop closure", "global_grid.yaml"), ("without (RFID-SLAM alone)", "global_grid_without_loops.yaml")]
    grids = [(name, os.path.join(maps, f)) for name, f in grids if os.path.exists(os.path.join(maps, f))]
    if len(grids) == 1:
        grids = [("RFID-SLAM", grids[0][1])]
    rows = []
    for name, grid in grids:
        for tol in (1, 2):
            try:
                q = map_quality.map_quality(grid, truth_yaml, tolerance=tol, unknown_is_free=unknown_is_free, hits=hits)
                rows.append((name, q))
            except (OSError, ValueError, KeyError) as e:
                L.append("Map quality not measured: %s.\n" % e)
                return
    L.append("Map quality: the global grid against the true building map (`%s`), both in the map frame (aligned by "
             "the agents' known start poses). True walls: the cells the simulated lasers can hit (solid cells beside open "
             "ones; solid: occupied%s). Precision: built occupied cells with a true wall within the tolerance; "
             "recall: true wall cells bordering what the grid saw free that the grid marks occupied within it "
             "(`bench/global_map_quality` reruns it on any run's output)%s:\n" % (
                 os.path.basename(truth_yaml), "" if unknown_is_free else ", and unknown as the simulator takes it",
                 "; recall of hit walls: of the true wall cells where the robots' scans (every %dth, placed at the "
                 "true poses) really ended, the share the grid marks occupied within the tolerance (a wall a ray "
                 "only passed beside, through a doorway, is not counted)" % readers.SCAN_EVERY if hits is not None
                 else ""))
    with_hits = hits is not None and all("recall_of_hit_walls" in r for _, r in rows)
    L.append("| grid | tolerance | precision | recall | %sbuilt occupied cells | true wall cells seen |%s" % (
        "recall of hit walls | " if with_hits else "", " true wall cells hit |" if with_hits else ""))
    L.append("|---|---|---:|---:|---:|---:|%s" % ("---:|---:|" if with_hits else ""))
    for name, r in rows:
        L.append("| %s | %d cell%s (%.2f m) | %.3f | %.3f | %s%d | %d |%s" % (
            name, r["tolerance_cells"], "" if r["tolerance_cells"] == 1 else "s",
            r["tolerance_cells"] * r["resolution_m"], r["precision"], r["recall"],
            "%.3f | " % r["recall_of_hit_walls"] if with_hits else "", r["built_occupied_cells"],
            r["true_occupied_seen_cells"], " %d |" % r["true_walls_hit_cells"] if with_hits else ""))
    L.append("")
    q = {"precision": rows[0][1]["precision"], "recall": rows[0][1]["recall"],
         "precision_2_cells": rows[1][1]["precision"], "recall_2_cells": rows[1][1]["recall"]}
    if len(rows) == 4:
        q.update({"precision_without_loops": rows[2][1]["precision"], "recall_without_loops": rows[2][1]["recall"]})
    if with_hits:
        q["recall_of_hit_walls"] = rows[0][1]["recall_of_hit_walls"]
        if len(rows) == 4:
            q["recall_of_hit_walls_without_loops"] = rows[2][1]["recall_of_hit_walls"]
    summary["map_quality"] = q


def loop_closure_table(L, loop_rows):
    """Each robot's position error at the global grid's keyframes: its odometry, RFID-SLAM's corrected path, and the
    placement after the laser loop closure (the last one, over the whole mission)."""
    if not loop_rows:
        return
    L.append("Trajectory errors at the global grid's keyframes (position RMS against ground truth, m): each robot's "
             "odometry, RFID-SLAM's corrected path, and the keyframes as the laser loop closure placed them "
             "(`/station/<robot>/loop_closed_path`; its last run, over the whole mission; "
             "`trajectories/<robot>_loop_closed.tum`):\n")
    L.append("| robot | keyframes | odometry | RFID-SLAM | with laser loop closure | change against RFID-SLAM |")
    L.append("|---|---:|---:|---:|---:|---:|")
    for r in loop_rows:
        L.append("| %s | %d | %.3f | %.3f | %.3f | %+.0f %% |" % (
            r["agent"], r["keyframes"], r["odometry_rms_m"], r["rfid_slam_rms_m"], r["loop_closed_rms_m"],
            100.0 * (r["loop_closed_rms_m"] - r["rfid_slam_rms_m"]) / max(r["rfid_slam_rms_m"], 1e-9)))
    if len(loop_rows) > 1:
        e = np.concatenate([r["errors"] for r in loop_rows], axis=1)
        o, c, lc = rms(e[1]), rms(e[2]), rms(e[0])
        L.append("| **robots jointly** | %d | %.3f | %.3f | %.3f | %+.0f %% |" % (
            e.shape[1], o, c, lc, 100.0 * (lc - c) / max(c, 1e-9)))
    L.append("")


def maps_section(L, out, facts, height, summary, truth_yaml=None, unknown_is_free=False, loop_rows=(), hits=None):
    L.append("## Maps\n")
    maps = os.path.join(out, "maps")

    def have(name):
        return os.path.exists(os.path.join(maps, name))
    if have("global_grid.png"):
        L.append("Global occupancy grid at the station: every robot's laser scans (a keyframe every %s of travel), "
                 "rendered with log-odds (eq 5.2) along the trajectories corrected by RFID-SLAM%s (`maps/global_grid.pgm` "
                 "+ `.yaml` load in map_server):\n" % (
                     _fmt(facts.keyframe_distance, "m"),
                     " and then by laser loop closure over the keyframes (rescue_slam LaserLoopCloser; "
                     "`maps/global_grid_without_loops.*` without it)" if have("global_grid_without_loops.yaml") else ""))
        L.append("![global grid](maps/global_grid.png)\n")
        if truth_yaml and have("global_grid.yaml"):
            map_quality_table(L, maps, truth_yaml, summary, unknown_is_free, hits)
        loop_closure_table(L, loop_rows)
    else:
        L.append("The station's global grid wrote no image in this run.\n")
    if have("lurker1_elevation_height.png"):
        L.append("The Lurker's elevation map from its tilted laser (%s down; thesis 5.3, Fig. 5.6 pattern; the local "
                 "%s map rolling with the robot, in its odometry frame): height (blue %s to red %s), smoothed, and "
                 "standard deviation (black 0 to white 0.10 m); then the global elevation map, patches anchored at the "
                 "Lurker's tag reads and re-placed along its corrected trajectory:\n" % (
                     _fmt(facts.tilt_deg, "degrees", "%.0f"), _fmt(facts.elevation_size_m, "m square", "%.0f"),
                     _fmt(facts.height_min, "m"), _fmt(facts.height_max, "m")))
        imgs = ["lurker1_elevation_height.png", "lurker1_elevation_height_smoothed.png", "lurker1_elevation_sigma.png",
                "lurker1_elevation_global_height.png"]
        L.append(" ".join("![%s](maps/%s)" % (i.replace(".png", ""), i) for i in imgs if have(i)) + "\n")
        if height:
            L.append("The Lurker's height from its 3D pose tracker (IMU pitch, visual odometry distance, corrected by the "
                     "map under it) against the true ground height: RMS %.3f m, largest %.3f m, %+.3f m at the end.%s\n" % (
                         height[0], height[2], height[1],
                         " A height error left after the stairs (where the distance from visual odometry is least "
                         "reliable) is not observable from the map afterwards: the ground ahead is measured from the "
                         "same height." if abs(height[1]) > 0.1 else ""))
            summary["lurker1_height_rms_m"] = height[0]
        L.append("Accuracy against the simulator's height field: `bench/elevation_accuracy`; speed against OctoMap: "
                 "`bench/elevation_vs_octomap` (README of rescue_mapping).\n")
    if have("intel_corrected.png"):
        L.append("A real building for comparison: the Intel Research Lab's corrected laser log (Radish; `../shared/data`, "
                 "not in a user's clone) rendered by the same occupancy grid (`render_laser_log`):\n")
        L.append("![Intel lab](maps/intel_corrected.png)\n")
    if have("lurker1_octomap.bt"):
        L.append("OctoMap of the Lurker's tilted-laser sweeps: `maps/lurker1_octomap.bt` (%.1f MiB; open with octovis).\n"
                 % (os.path.getsize(os.path.join(maps, "lurker1_octomap.bt")) / 2**20))


def exploration_section(L, exploration, summary):
    """exploration: None, or dict(robots {name: mode}, curves, tags {agent: n}, free_m2, plans)."""
    L.append("## Exploration\n")
    if not exploration:
        L.append("No robot explored in this run (every agent followed its scenario route).\n")
        return
    modes, curves, tags = exploration["robots"], exploration["curves"], exploration["tags"]
    explorers = sorted(a for a, m in modes.items() if m == "explore")
    L.append("Robots exploring by themselves (rescue_explore/LocalExplorer: frontiers on the local grid, the visits "
             "remembered by the tags, A* and path following, tag releases by the deployment policy): %s. The area is "
             "scored against the true map (free cells within 4 m and line of sight of the ground truth), which no "
             "explorer sees.\n" % (", ".join(explorers) or "none"))
    L.append("| robot | mode | area seen (m²) | tags released | area per tag (m²) |")
    L.append("|---|---|---:|---:|---:|")
    for a in sorted(modes):
        area = curves[a][-1][1] if a in curves else 0.0
        n = tags.get(a, 0)
        L.append("| %s | %s | %.1f | %d | %s |" % (a, modes[a], area, n, "%.1f" % (area / n) if n else "-"))
    team = curves["team"][-1][1] if "team" in curves else 0.0
    free = exploration["free_m2"]
    L.append("| team | | %.1f of %.0f (%.0f %%) | %d | |\n" % (team, free, 100.0 * team / free, sum(tags.values())))
    L.append("![area over time](exploration.png)\n")
    L.append("![explored area](maps/explored.png)\n")
    # The monitoring agent's orders: GOTO_RFID = 0, STOP = 1, GLOBAL_PLAN_TERMINATION = 2 (rescue_msgs/MonitorCommand).
    cmds = exploration.get("monitor", [])
    tasks, steps, ends, busy = {}, {}, {}, set()
    for _, robot, kind, _ in sorted(cmds):
        if kind == 0:
            steps[robot] = steps.get(robot, 0) + 1
            if robot not in busy:
                tasks[robot] = tasks.get(robot, 0) + 1
                busy.add(robot)
        elif kind == 2:
            ends[robot] = ends.get(robot, 0) + 1
            busy.discard(robot)
    L.append("The monitoring agent at the station (rescue_explore/MonitoringAgent, thesis 6.4.3) watches each robot's hop "
             "distance to the frontier tags every 30 s and sends robots more than 5 hops away (or out of frontiers) "
             "along a conflict-free multi-robot plan over the tag graph (sequential GA), tag by tag with GotoRfid.\n")
    if cmds:
        L.append("| robot | global tasks | tag steps ordered | returns to local exploration |")
        L.append("|---|---:|---:|---:|")
        for r in sorted(set(steps) | set(ends)):
            L.append("| %s | %d | %d | %d |" % (r, tasks.get(r, 0), steps.get(r, 0), ends.get(r, 0)))
        L.append("\nConflicts left in the issued plans: %d.\n" % exploration.get("monitor_conflicts", 0))
    else:
        L.append("It issued no plan in this run: no robot was in a local minimum (more than 5 hops from every "
                 "frontier tag) at an evaluation.\n")
    summary["exploration"] = {"team_area_m2": team, "free_area_m2": exploration["free_m2"],
                              "monitor_global_tasks": sum(tasks.values()), "monitor_steps": sum(steps.values()),
                              "monitor_conflicts": exploration.get("monitor_conflicts", 0),
                              "robots": {a: {"mode": modes[a], "area_m2": curves[a][-1][1] if a in curves else 0.0,
                                             "tags_released": tags.get(a, 0)} for a in modes}}


def write_report(path, ctx):
    """ctx: scenario, scenario_path, agents {name: type}, run, summary, rows, rfid_rows, drivers, emulated, facts,
    height, geo, out."""
    sc, summary, facts = ctx["scenario"], ctx["summary"], ctx["facts"]
    L = ["# Demo mission report: %s\n" % sc.get("name", "")]
    L.append("Scenario `%s`, seed %s, %.0f s of simulated time, %d agents, map `%s`%s. Generated by `scripts/demo_report.py` "
             "from `demo.bag`; every number below is computed from the recorded run.\n" % (
                 os.path.basename(ctx["scenario_path"]), sc.get("seed"), summary["sim_seconds"], len(ctx["agents"]), sc["map"],
                 "; the simulator was paced by the stack (it steps on once the estimators have taken each step's data)"
                 if facts.pace else ""))
    L.append("![trajectories](map_trajectories.png)\n")
    agents_table(L, ctx["agents"], ctx["run"], summary)
    tracking_table(L, ctx["rows"])
    drivers_section(L, ctx["drivers"], ctx["emulated"], facts, summary)
    bringup_section(L, ctx.get("bringup"), ctx.get("t0", 0.0), ctx.get("t0", 0.0) + summary["sim_seconds"], summary)
    rfid_section(L, ctx["rfid_rows"], facts)
    if ctx.get("link") is not None:
        link_delivery.section(L, ctx["link"], summary, summary["radio_connected_fraction"])
    exploration_section(L, ctx.get("exploration"), summary)
    annotations_section(L, ctx["run"], [a for a in ("zerg1", "zerg2", "lurker1") if a in ctx["run"].truth],
                        ctx.get("t0", 0.0), summary)
    victims_section(L, ctx["out"], sc, ctx["run"], ctx.get("t0", 0.0), summary)
    command_post.section(L, ctx["out"], sc, ctx["run"], ctx.get("t0", 0.0), summary)
    maps_section(L, ctx["out"], facts, ctx["height"], summary, truth_map_yaml(ctx),
                 bool(ctx["scenario"].get("unknown_is_free", False)), ctx.get("loop_rows", ()), laser_hits(ctx["run"]))
    geo = ctx["geo"]
    L.append("## Files\n")
    L.append("- `trajectories/*.csv`: ground truth and estimates per agent (t, x, y, yaw; estimates with variances)")
    L.append("- `trajectories/*.tum`: the same in TUM format, for `evo_ape`, `evo_rpe` and `evo_traj`")
    L.append("- `trajectories.gpx` (GPX 1.1) and `trajectories.kml` (Google Earth): tracks, tags and victims in WGS84 "
             "around %.5f, %.5f" % (geo.lat0, geo.lon0))
    L.append("- `summary.json`: the figures of this report; `params.yaml`: the parameters the stack ran with")
    L.append("- `demo.bag`: the recorded run (all topics but images), replayable with `rosbag play --clock`")
    L.append("- `maps/mission.db`: the command post's mission store (SQLite); `maps/<responder>_wearable_queue.db`: "
             "each wearable's store-and-forward queue\n")
    L.append("## Not in this headless run\n")
    L.append("The operator GUIs (RoboGui, IncidentCommander) are rviz panels: `make demo-rviz` runs this mission with "
             "them.")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")
