"""Trajectory errors, computed with evo (the SLAM community's APE/RPE tool): estimates are associated with ground
truth by time stamp (evo.core.sync, at most MAX_DT apart) and compared in the map frame as they are (known start
pose, no alignment), so the figures are what a user gets from `evo_ape tum truth.tum estimate.tum` on the exported
TUM files."""
import math

import numpy as np
from evo.core import metrics, sync
from evo.core.metrics import PoseRelation, StatisticsType, Unit
from evo.core.trajectory import PoseTrajectory3D

MAX_DT = 0.05  # s: ground truth comes at 50 Hz


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def to_map(est, start):
    """Odometry samples (in <agent>/odom) into the map frame through the agent's start transform."""
    sx, sy, sth = start
    c, s = math.cos(sth), math.sin(sth)
    return [(t, sx + c * x - s * y, sy + s * x + c * y, wrap(th + sth)) + tuple(rest) for t, x, y, th, *rest in est]


def trajectory(samples):
    """An evo trajectory of planar samples (t, x, y, yaw, ...), z = 0, quaternions about z; duplicate stamps
    dropped (evo wants them strictly increasing)."""
    pts, last = [], None
    for p in samples:
        if last is None or p[0] > last:
            pts.append(p)
            last = p[0]
    a = np.array([p[:4] for p in pts], dtype=float).reshape(-1, 4)
    half = a[:, 3] / 2.0
    quat = np.c_[np.cos(half), np.zeros(len(a)), np.zeros(len(a)), np.sin(half)]  # w x y z
    return PoseTrajectory3D(positions_xyz=np.c_[a[:, 1], a[:, 2], np.zeros(len(a))], orientations_quat_wxyz=quat,
                            timestamps=a[:, 0])


def position_at(samples, t, max_gap=1.0):
    """(x, y) of planar samples (t, x, y, ...) at time t, interpolated between the two around it; None if t lies
    outside them or in a gap longer than max_gap s."""
    if not samples or t < samples[0][0] or t > samples[-1][0]:
        return None
    k = int(np.searchsorted([p[0] for p in samples], t))
    if samples[k][0] == t:
        return samples[k][1], samples[k][2]
    a, b = samples[k - 1], samples[k]
    if b[0] - a[0] > max_gap:
        return None
    w = (t - a[0]) / (b[0] - a[0])
    return a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2])


def path_length(samples):
    return float(trajectory(samples).path_length) if len(samples) > 1 else 0.0


class TrajectoryErrors:
    """APE (position and heading) of an estimate against ground truth, RPE per metre travelled, and how often the
    position error lies inside twice the estimator's own standard deviation."""

    def __init__(self, truth, estimate, variances=None):
        ref, est = sync.associate_trajectories(trajectory(truth), trajectory(estimate), max_diff=MAX_DT)
        self.timestamps = est.timestamps
        ape = metrics.APE(PoseRelation.translation_part)
        ape.process_data((ref, est))
        self.position = ape.error                         # m, per associated sample
        rot = metrics.APE(PoseRelation.rotation_angle_deg)
        rot.process_data((ref, est))
        self.heading_deg = rot.error
        self.rpe_per_metre = float("nan")
        if ref.path_length > 2.0:
            rpe = metrics.RPE(PoseRelation.translation_part, delta=1.0, delta_unit=Unit.meters, all_pairs=False)
            try:
                rpe.process_data((ref, est))
                self.rpe_per_metre = float(rpe.get_statistic(StatisticsType.rmse))
            except metrics.MetricsException:
                pass
        self.sigma = None
        if variances:
            by_t = {p[0]: math.sqrt(max(p[4] + p[5], 0.0)) for p in variances}
            self.sigma = np.array([by_t.get(t, float("nan")) for t in self.timestamps])

    def __len__(self):
        return len(self.position)

    def summary(self, distance):
        pos = self.position
        out = {"samples": int(len(pos)), "distance_m": distance,
               "ate_rms_m": float(np.sqrt(np.mean(pos ** 2))), "max_m": float(pos.max()), "final_m": float(pos[-1]),
               "final_pct_of_distance": float(100.0 * pos[-1] / max(distance, 1e-9)),
               "yaw_rms_deg": float(np.sqrt(np.mean(self.heading_deg ** 2))), "rpe_rms_m_per_m": self.rpe_per_metre}
        if self.sigma is not None and np.isfinite(self.sigma).any():
            ok = np.isfinite(self.sigma)
            out["within_2sigma"] = float(np.mean(pos[ok] <= 2.0 * np.maximum(self.sigma[ok], 1e-9)))
        return out


def rms(values):
    v = np.asarray(values, dtype=float)
    return float(np.sqrt(np.mean(v ** 2))) if len(v) else float("nan")


def before_and_after(truth, odometry_in_map, corrected):
    """RFID-SLAM's effect on one agent: position errors of its odometry and of the station's corrected path, over
    the same span (the corrected path ends at the station's last update). None if either cannot be compared."""
    if len(corrected) < 2 or len(odometry_in_map) < 2:
        return None
    try:
        after = TrajectoryErrors(truth, corrected)
        t_end = after.timestamps[-1]
        before = TrajectoryErrors(truth, [p for p in odometry_in_map if p[0] <= t_end])
    except sync.SyncException:
        return None
    return before.position, after.position


def at_keyframes(truth, keyframes, *estimates):
    """Position errors (m) at the stamps of the loop-closed keyframe path, of it and of each other estimate
    (interpolated there), over the keyframes where all of them and the truth have a position; None if none has."""
    rows = []
    for t, x, y, *_ in keyframes:
        g = position_at(truth, t, max_gap=0.2)
        others = [position_at(e, t) for e in estimates]
        if g is None or any(o is None for o in others):
            continue
        rows.append([math.hypot(x - g[0], y - g[1])] + [math.hypot(o[0] - g[0], o[1] - g[1]) for o in others])
    return np.array(rows).T if rows else None


def laser_hits(truth, scans, mount=(0.0, 0.0, 0.0)):
    """The map-frame points where a robot's scans ended (returns short of range_max), each scan placed at the robot's
    true pose (the truth sample nearest its stamp) and laser mount: which walls its laser really hit."""
    if not truth or not scans:
        return np.zeros((0, 2))
    tt = np.array([p[0] for p in truth])
    out = []
    for t, angle_min, increment, range_max, ranges in scans:
        k = int(np.clip(np.searchsorted(tt, t), 0, len(tt) - 1))
        if k > 0 and abs(tt[k - 1] - t) < abs(tt[k] - t):
            k -= 1
        if abs(tt[k] - t) > 0.1:
            continue
        _, x, y, yaw = truth[k][:4]
        c, s = math.cos(yaw), math.sin(yaw)
        lx, ly, lyaw = x + c * mount[0] - s * mount[1], y + s * mount[0] + c * mount[1], yaw + mount[2]
        r = np.asarray(ranges, dtype=float)
        a = lyaw + angle_min + increment * np.arange(len(r))
        ok = np.isfinite(r) & (r > 0.02) & (r < range_max)
        out.append(np.c_[lx + r[ok] * np.cos(a[ok]), ly + r[ok] * np.sin(a[ok])])
    return np.concatenate(out) if out else np.zeros((0, 2))


def height_errors(true_heights, estimated_heights):
    """A 3D pose tracker's height against the true ground height under the agent: (RMS, final, largest |error|)
    in m, or None. Matched to the nearest truth sample within 0.1 s."""
    if not true_heights or not estimated_heights:
        return None
    tt = np.array([t for t, _ in true_heights])
    tz = np.array([z for _, z in true_heights])
    errs = []
    for t, z in estimated_heights:
        k = int(np.clip(np.searchsorted(tt, t), 0, len(tt) - 1))
        if k > 0 and abs(tt[k - 1] - t) < abs(tt[k] - t):
            k -= 1
        if abs(tt[k] - t) < 0.1:
            errs.append(z - tz[k])
    if not errs:
        return None
    e = np.array(errs)
    return rms(e), float(e[-1]), float(np.abs(e).max())


def radio_connected_fraction(radio, station="station"):
    """Fraction of the radio samples in which each agent had a link to the station."""
    connected = {}
    for _, links in radio:
        for a, b, ok in links:
            if station in (a, b):
                connected.setdefault(b if a == station else a, []).append(ok)
    return {n: float(np.mean(v)) for n, v in connected.items()}
