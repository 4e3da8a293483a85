"""The area agents have seen: free cells of the true map (map_server YAML + PGM or PNG; unknown cells solid, as
rescue_sim treats them) within a laser's range and line of sight of the points of their ground-truth trajectories.
Scores exploration against the truth, which no explorer sees: the demo report, explore_sim.test, bench/exploration."""
import math
import os

import numpy as np
import yaml


def load_map(yaml_path):
    """(free, solid, resolution, origin_xy) with row 0 at the map's lower edge (y = origin y)."""
    with open(yaml_path) as f:
        meta = yaml.safe_load(f)
    image = os.path.join(os.path.dirname(yaml_path), meta["image"])
    with open(image, "rb") as f:
        data = f.read()
    if image.endswith(".pgm"):
        magic, w, h, maxval, offset = _pgm_header(data)
        pixels = np.frombuffer(data, dtype=np.uint8, count=w * h, offset=offset).reshape(h, w)
    else:  # PNG through matplotlib (python3-matplotlib), grey levels
        import matplotlib.image
        img = matplotlib.image.imread(image)
        if img.ndim == 3:
            img = img[..., :3].mean(axis=2)
        pixels = (img * 255.0 if img.max() <= 1.0 else img).astype(np.uint8)
    p = pixels.astype(np.float64) / 255.0
    occupancy = p if meta.get("negate", 0) else 1.0 - p
    free = occupancy < meta["free_thresh"]
    solid = ~free  # occupied and unknown: a laser stops at both (rescue_sim's rule)
    origin = meta["origin"]
    return free[::-1].copy(), solid[::-1].copy(), float(meta["resolution"]), (float(origin[0]), float(origin[1]))


def _pgm_header(data):
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    return fields[0], int(fields[1]), int(fields[2]), int(fields[3]), pos + 1


def seen_cells(world, points, max_range=4.0, rays=360):
    """Boolean grid of the free cells seen from any of the points (x, y in the map frame)."""
    free, solid, res, (ox, oy) = world
    h, w = free.shape
    seen = np.zeros_like(free)
    angles = np.linspace(0.0, 2.0 * math.pi, rays, endpoint=False)
    steps = np.arange(0.0, max_range, res / 2.0)
    dx, dy = np.cos(angles)[:, None] * steps[None, :], np.sin(angles)[:, None] * steps[None, :]
    for x, y in points:
        i = np.floor((x + dx - ox) / res).astype(int)
        j = np.floor((y + dy - oy) / res).astype(int)
        inside = (i >= 0) & (j >= 0) & (i < w) & (j < h)
        ic, jc = np.clip(i, 0, w - 1), np.clip(j, 0, h - 1)
        blocked = solid[jc, ic] | ~inside
        # Up to (not including) the first solid sample of each ray.
        first = np.where(blocked.any(axis=1), blocked.argmax(axis=1), blocked.shape[1])
        keep = np.arange(blocked.shape[1])[None, :] < first[:, None]
        seen[jc[keep], ic[keep]] = True
    return seen & free


def area_m2(world, seen):
    return float(seen.sum()) * world[2] ** 2


def min_clearance(world, points):
    """The smallest distance (m) from the points to a solid cell (within 1 m; 1.0 if none that close)."""
    free, solid, res, (ox, oy) = world
    h, w = solid.shape
    r = int(math.ceil(1.0 / res))
    best = 1.0
    for x, y in points:
        ci, cj = int((x - ox) / res), int((y - oy) / res)
        i0, i1, j0, j1 = max(0, ci - r), min(w, ci + r + 1), max(0, cj - r), min(h, cj + r + 1)
        jj, ii = np.nonzero(solid[j0:j1, i0:i1])
        if len(ii):
            d = np.hypot(ox + (ii + i0 + 0.5) * res - x, oy + (jj + j0 + 0.5) * res - y).min() - res / 2.0
            best = min(best, float(d))
    return best


def trajectory_points(samples, spacing=0.25):
    """(x, y) every `spacing` m along [(t, x, y, ...)] samples, with the time of each: [(t, x, y)]."""
    out = []
    for s in samples:
        if not out or math.hypot(s[1] - out[-1][1], s[2] - out[-1][2]) >= spacing:
            out.append((s[0], s[1], s[2]))
    return out


def coverage_over_time(world, trajectories, period=10.0, max_range=4.0):
    """{agent: [(t, m^2 seen by it so far)], "team": [(t, m^2 seen by anyone)]}, and each agent's final seen grid."""
    pts = {a: trajectory_points(tr) for a, tr in trajectories.items() if tr}
    if not pts:
        return {}, {}
    t0 = min(p[0][0] for p in pts.values())
    t1 = max(p[-1][0] for p in pts.values())
    seen = {a: np.zeros_like(world[0]) for a in pts}
    curves = {a: [] for a in pts}
    curves["team"] = []
    done = {a: 0 for a in pts}
    t = t0
    while True:
        for a, p in pts.items():
            new = [(x, y) for (tt, x, y) in p[done[a]:] if tt <= t]
            if new:
                seen[a] |= seen_cells(world, new, max_range)
                done[a] += len(new)
            curves[a].append((t - t0, area_m2(world, seen[a])))
        team = np.zeros_like(world[0])
        for g in seen.values():
            team |= g
        curves["team"].append((t - t0, area_m2(world, team)))
        if t >= t1:
            break
        t = min(t + period, t1)
    return curves, seen
