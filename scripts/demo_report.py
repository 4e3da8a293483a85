#!/usr/bin/env python3
"""Turns a recorded demo run into out/: trajectories (CSV, TUM, GPX 1.1, KML), map and error plots, an error table
and report.md. Every figure is computed from the bag, the scenario and the parameters of the run.

  demo_report.py --bag out/demo.bag --scenario rescue_sim/scenarios/demo.yaml --out out/ [--params out/params.yaml]

The parts live in scripts/rescue_report/: readers, metrics (evo), exporters (gpxpy, simplekml) and report."""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from rescue_report import coverage, exporters, link_delivery, metrics, readers, report  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bag", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--params", help="rosparam dump of the run (default: OUT/params.yaml if it exists)")
    a = ap.parse_args()
    tdir = os.path.join(a.out, "trajectories")
    os.makedirs(tdir, exist_ok=True)
    sc = readers.read_scenario(a.scenario)
    agents = {ag["name"]: ag.get("type", "zerg") for ag in sc["agents"]}
    run = readers.read_bag(a.bag)
    if not run.truth:
        print("demo_report: the bag %s has no ground truth" % a.bag, file=sys.stderr)
        return 1
    params = readers.Parameters.load(a.params or os.path.join(a.out, "params.yaml"))
    drivers, emulated = readers.driver_status(a.bag)
    bringup = readers.bringup_status(a.bag)
    # Without the simulator's static start transforms (the station publishes map -> <agent>/odom), the known entry
    # poses come from the scenario.
    for name, start in readers.scenario_starts(sc).items():
        run.starts.setdefault(name, start)
    t0 = min(tr[0][0] for tr in run.truth.values())

    # Readers -> metrics.
    est_map = {name: metrics.to_map(est, run.starts[name.split(" ")[0]]) for name, est in run.odom.items()
               if name.split(" ")[0] in run.starts}
    names = [n for a_ in agents for n in (a_, a_ + readers.WHEEL_ONLY) if n == a_ or n in est_map]
    rows, errors = [], {}
    for name in names:
        agent = name.split(" ")[0]
        tr = run.truth.get(agent, [])
        dist = metrics.path_length(tr)
        if name in est_map and len(tr) > 1 and len(est_map[name]) > 1:
            e = errors[name] = metrics.TrajectoryErrors(tr, est_map[name], variances=est_map[name])
            estimator = report.ESTIMATORS.get(agents[agent], "odometry") if name == agent else "baseline: slip-sensitive wheel odometry alone"
            rows.append(dict(agent=agent, type=agents[agent], estimator=estimator, **e.summary(dist)))
        else:
            rows.append({"agent": agent, "type": agents[agent], "estimator": "none yet", "distance_m": dist})
    rfid_rows = []
    for name in agents:
        if name in run.corrected and name in est_map and run.truth.get(name):
            ba = metrics.before_and_after(run.truth[name], est_map[name], run.corrected[name])
            if ba:
                rfid_rows.append({"agent": name, "type": agents[name], "before_rms_m": metrics.rms(ba[0]),
                                  "after_rms_m": metrics.rms(ba[1]), "before": ba[0], "after": ba[1],
                                  "tags_read": len(run.detections.get(name, ()))})
    # The global grid's laser loop closure, at its keyframes: odometry, RFID-SLAM, and the loop-closed placement.
    loop_rows = []
    for name in agents:
        kf = run.loop_closed.get(name, [])
        if len(kf) > 1 and name in est_map and name in run.corrected and run.truth.get(name):
            e = metrics.at_keyframes(run.truth[name], kf, est_map[name], run.corrected[name])
            if e is not None:
                loop_rows.append({"agent": name, "type": agents[name], "keyframes": int(e.shape[1]),
                                  "loop_closed_rms_m": metrics.rms(e[0]), "odometry_rms_m": metrics.rms(e[1]),
                                  "rfid_slam_rms_m": metrics.rms(e[2]), "errors": e})
    height = metrics.height_errors(*run.heights["lurker1"]) if "lurker1" in run.heights else None

    # Exporters.
    for name, tr in run.truth.items():
        exporters.write_truth_csv(os.path.join(tdir, name + "_ground_truth.csv"), tr, t0)
        exporters.write_tum(os.path.join(tdir, name + "_ground_truth.tum"), tr)
    for name, est in est_map.items():
        base = name.split(" ")[0] + ("_wheel_odometry" if name != name.split(" ")[0] else "_odometry")
        exporters.write_estimate_csv(os.path.join(tdir, base + ".csv"), est, t0)
        exporters.write_tum(os.path.join(tdir, base + ".tum"), est)
    for name, path in run.corrected.items():
        if len(path) > 1:
            exporters.write_tum(os.path.join(tdir, name + "_rfid_slam.tum"), path)
    for name, path in run.loop_closed.items():
        if len(path) > 1:
            exporters.write_tum(os.path.join(tdir, name + "_loop_closed.tum"), path)
    exporters.plot_map(os.path.join(a.out, "map_trajectories.png"), sc, a.scenario, run.truth, est_map, run.drops)
    exporters.plot_errors(os.path.join(a.out, "odometry_error.png"), agents, errors, t0)
    geo = exporters.Geo(sc.get("geo_origin", {}))
    tracks = [(n + " ground truth", exporters.decimate(tr)) for n, tr in run.truth.items()]
    tracks += [(n + " odometry", exporters.decimate(e)) for n, e in est_map.items()]
    wpts = [("victim %d" % v.get("id", 0), "victim (temperature %.1f C)" % v.get("temperature", 36.5), v["x"], v["y"], None)
            for v in sc.get("victims", [])]
    wpts += [("tag " + uid, "dropped by " + agent, x, y, t) for t, agent, uid, x, y in run.drops]
    wpts += [("tag " + tg["uid"], "pre-placed", tg["x"], tg["y"], None) for tg in sc.get("tags", [])]
    exporters.write_gpx(os.path.join(a.out, "trajectories.gpx"), geo, tracks, wpts)
    exporters.write_kml(os.path.join(a.out, "trajectories.kml"), geo, tracks, wpts)

    # Exploration: what the robots' lasers saw of the true map, over time.
    exploration = None
    robots = {ag["name"]: ag.get("mode", "route") for ag in sc["agents"] if ag.get("type", "zerg") != "pedestrian"}
    if any(m == "explore" for m in robots.values()):
        world = coverage.load_map(os.path.join(os.path.dirname(a.scenario), sc["map"]))
        curves, seen = coverage.coverage_over_time(world, {r: run.truth.get(r, []) for r in robots})
        os.makedirs(os.path.join(a.out, "maps"), exist_ok=True)
        exporters.plot_exploration(os.path.join(a.out, "exploration.png"), os.path.join(a.out, "maps", "explored.png"),
                                   sc, world, curves, seen)
        tags = {}
        for _, agent, _, _, _ in run.drops:
            tags[agent] = tags.get(agent, 0) + 1
        exploration = {"robots": robots, "curves": curves, "tags": {r: tags.get(r, 0) for r in robots},
                       "free_m2": coverage.area_m2(world, world[0]), "monitor": run.monitor_cmds,
                       "monitor_conflicts": run.monitor_conflicts}

    # The report.
    summary = {"scenario": sc.get("name"), "sim_seconds": max(tr[-1][0] for tr in run.truth.values()) - t0,
               "agents": rows, "rfid_slam": [{k: v for k, v in r.items() if k not in ("before", "after")} for r in rfid_rows],
               "laser_loop_closure": [{k: v for k, v in r.items() if k != "errors"} for r in loop_rows],
               "tags_dropped": len(run.drops), "tags_preplaced": len(sc.get("tags", [])),
               "radio_connected_fraction": metrics.radio_connected_fraction(run.radio)}
    facts = report.Facts(params, drivers, run.tilts)
    link = link_delivery.read(a.bag)
    report.write_report(os.path.join(a.out, "report.md"), {
        "scenario": sc, "scenario_path": a.scenario, "agents": agents, "run": run, "summary": summary, "rows": rows,
        "rfid_rows": rfid_rows, "loop_rows": loop_rows, "drivers": drivers, "emulated": emulated, "bringup": bringup,
        "facts": facts, "height": height,
        "geo": geo, "out": a.out, "exploration": exploration, "t0": t0, "link": link})
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    print("demo_report: wrote %s" % os.path.join(a.out, "report.md"))
    for r in summary.get("team_link", {}).get("agents", []):
        print("  %-11s team link: produced %d, delivered %d (%d late, max %.1f s), lost %d" % (
            r["agent"], r["produced"], r["delivered"], r["late"], r["max_delay_s"], r["lost"]))
    for r in rows:
        if "ate_rms_m" in r:
            print("  %-11s ATE RMS %.3f m over %.1f m" % (r["agent"], r["ate_rms_m"], r["distance_m"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
