"""Files a user opens in other tools: trajectories as CSV and TUM (for evo_ape / evo_traj), GPX 1.1 (gpxpy) and KML
(simplekml) in WGS84, and the report's plots (matplotlib).

Frames: the simulator's map frame has x east and y north at the scenario's geo_origin; positions are converted to
WGS84 by solving the direct geodesic problem from that origin (GeographicLib), not by a flat-earth approximation."""
import csv
import datetime
import os

import sys

import gpxpy.gpx
import simplekml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "rescue_command", "src"))
from rescue_command.geo import MapFrame  # noqa: E402

from .metrics import trajectory  # noqa: E402

COLOURS = ["#e03c3c", "#2ca02c", "#3c78ff", "#ff9f00", "#c83cc8", "#17becf", "#8c564b", "#7f7f7f"]


class Geo:
    """Map (x east, y north, m) to WGS84 (lat, lon in degrees) around the scenario's geo_origin: the command post's
    MapFrame (rescue_command/geo.py), so that the report and the command post place everything alike."""

    def __init__(self, origin):
        self.lat0 = origin.get("latitude", 47.99)
        self.lon0 = origin.get("longitude", 7.85)
        self.alt0 = origin.get("altitude", 0.0)
        self._frame = MapFrame(self.lat0, self.lon0, self.alt0)

    def __call__(self, x, y):
        return self._frame.to_wgs84(x, y)


def utc(t):
    return datetime.datetime.fromtimestamp(t, datetime.timezone.utc)


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def write_truth_csv(path, samples, t0):
    write_csv(path, ["t_s", "x_m", "y_m", "yaw_rad"],
              [(round(t - t0, 3), round(x, 4), round(y, 4), round(th, 5)) for t, x, y, th in samples])


def write_estimate_csv(path, samples, t0):
    write_csv(path, ["t_s", "x_m", "y_m", "yaw_rad", "var_x_m2", "var_y_m2", "var_yaw_rad2"],
              [(round(t - t0, 3), round(x, 4), round(y, 4), round(th, 5), "%.3g" % vx, "%.3g" % vy, "%.3g" % vth)
               for t, x, y, th, vx, vy, vth in samples])


def write_tum(path, samples):
    """TUM trajectory format (t x y z qx qy qz qw per line, absolute stamps), written by evo itself."""
    from evo.tools import file_interface
    file_interface.write_tum_trajectory_file(path, trajectory(samples))


def decimate(samples, step=1.0):
    """(t, x, y) every `step` seconds, for GPX and KML."""
    out, last = [], -1e18
    for p in samples:
        if p[0] - last >= step:
            out.append((p[0], p[1], p[2]))
            last = p[0]
    return out


def write_gpx(path, geo, tracks, waypoints):
    """tracks: [(name, [(t, x, y)])]; waypoints: [(name, description, x, y, t or None)]."""
    g = gpxpy.gpx.GPX()
    g.creator = "rescue stack demo"
    for name, desc, x, y, t in waypoints:
        lat, lon = geo(x, y)
        g.waypoints.append(gpxpy.gpx.GPXWaypoint(lat, lon, elevation=geo.alt0, time=utc(t) if t else None, name=name,
                                                 description=desc))
    for name, pts in tracks:
        trk = gpxpy.gpx.GPXTrack(name=name)
        seg = gpxpy.gpx.GPXTrackSegment()
        for t, x, y in pts:
            lat, lon = geo(x, y)
            seg.points.append(gpxpy.gpx.GPXTrackPoint(lat, lon, elevation=geo.alt0, time=utc(t)))
        trk.segments.append(seg)
        g.tracks.append(trk)
    with open(path, "w") as f:
        f.write(g.to_xml(version="1.1"))


def write_kml(path, geo, tracks, waypoints):
    kml = simplekml.Kml(name="rescue stack demo")
    for k, (name, pts) in enumerate(tracks):
        line = kml.newlinestring(name=name, coords=[(geo(x, y)[1], geo(x, y)[0], geo.alt0) for _, x, y in pts])
        line.tessellate = 1
        rgb = COLOURS[k % len(COLOURS)].lstrip("#")
        line.style.linestyle.color = "ff" + rgb[4:6] + rgb[2:4] + rgb[0:2]  # KML: aabbggrr
        line.style.linestyle.width = 3
    for name, desc, x, y, _ in waypoints:
        lat, lon = geo(x, y)
        kml.newpoint(name=name, description=desc, coords=[(lon, lat, geo.alt0)])
    kml.save(path)


def plot_map(path, scenario, scenario_path, truth, estimates, drops):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import yaml
    yml = os.path.join(os.path.dirname(scenario_path), scenario["map"])
    with open(yml) as f:
        mp = yaml.safe_load(f)
    img = plt.imread(os.path.join(os.path.dirname(yml), mp["image"]))
    res, (ox, oy) = mp["resolution"], mp["origin"][:2]
    fig, ax = plt.subplots(figsize=(12, 10))
    ax.imshow(img, cmap="gray", extent=[ox, ox + img.shape[1] * res, oy, oy + img.shape[0] * res], origin="upper", vmin=0, vmax=1)
    for k, name in enumerate(ag["name"] for ag in scenario["agents"]):
        col = COLOURS[k % len(COLOURS)]
        tr = truth.get(name, [])
        if tr:
            ax.plot([p[1] for p in tr], [p[2] for p in tr], "-", color=col, lw=2, label=name + " ground truth")
        if name in estimates:
            e = estimates[name]
            ax.plot([p[1] for p in e], [p[2] for p in e], "--", color=col, lw=1.2, label=name + " odometry")
    for _, _, _, x, y in drops:
        ax.plot(x, y, "o", ms=5, mfc="none", mec="#00bcd4")
    for tg in scenario.get("tags", []):
        ax.plot(tg["x"], tg["y"], "s", ms=6, mfc="none", mec="#00bcd4")
    for v in scenario.get("victims", []):
        ax.plot(v["x"], v["y"], "*", ms=16, color="red")
        ax.annotate("victim %d" % v.get("id", 0), (v["x"], v["y"]), textcoords="offset points", xytext=(6, 6), color="red")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    ax.set_title("%s: trajectories (solid: ground truth, dashed: odometry); squares: pre-placed tags, circles: dropped tags"
                 % scenario.get("name", ""), fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_errors(path, agents, errors, t0):
    """errors: name -> TrajectoryErrors; the error over time and the estimator's own 2-sigma bound."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(10, 4))
    for k, name in enumerate(agents):
        e = errors.get(name)
        if e is None or not len(e):
            continue
        col = COLOURS[k % len(COLOURS)]
        ax.plot(e.timestamps - t0, e.position, color=col, label=name + " position error")
        if e.sigma is not None:
            ax.plot(e.timestamps - t0, 2 * e.sigma, ":", color=col, label=name + " 2 sigma")
    _save_time_plot(plt, fig, ax, path, "m", "Odometry error against ground truth, and the estimator's own 2-sigma bound")


def _save_time_plot(plt, fig, ax, path, ylabel, title):
    """Labels, legend and file of a plot over time (seconds on x)."""
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_exploration(path_curves, path_map, scenario, world, curves, seen):
    """The area seen over time (per robot and for the team) and the map with each robot's seen cells in its colour."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    names = [ag["name"] for ag in scenario["agents"]]
    fig, ax = plt.subplots(figsize=(10, 4))
    for k, name in enumerate(names):
        if name in curves:
            ax.plot([c[0] for c in curves[name]], [c[1] for c in curves[name]], color=COLOURS[k % len(COLOURS)], label=name)
    if "team" in curves:
        ax.plot([c[0] for c in curves["team"]], [c[1] for c in curves["team"]], "k-", lw=2.5, label="team")
    _save_time_plot(plt, fig, ax, path_curves, "area seen (m$^2$)",
                    "Free area of the true map seen by the robots' lasers (4 m, line of sight)")
    free, _, res, (ox, oy) = world
    h, w = free.shape
    rgb = np.ones((h, w, 3))
    rgb[~free] = 0.25
    for k, name in enumerate(names):
        if name in seen:
            c = matplotlib.colors.to_rgb(COLOURS[k % len(COLOURS)])
            rgb[seen[name]] = 0.55 * np.array(c) + 0.45
    fig, ax = plt.subplots(figsize=(12, 10))
    ax.imshow(rgb[::-1], extent=[ox, ox + w * res, oy, oy + h * res], origin="upper")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    ax.set_title("Explored: the free cells each robot saw (its colour; white: unseen, grey: walls and unknown)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path_map, dpi=110)
    plt.close(fig)
