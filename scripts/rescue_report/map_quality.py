"""How well a built occupancy grid matches the true building map (issue 19, part 4).

Both maps are map_server images with their YAML (resolution, origin, thresholds, negate); the built grid is in the
map frame, which the station aligns with the simulator's world through the agents' known start poses, so no further
alignment is made. The true walls are the cells a laser can hit in the simulated building: solid cells with an open
cell among their 8 neighbours, where solid means occupied or, as the simulator takes a laser map's unknown cells
unless the scenario says `unknown_is_free`, unknown (a real laser map such as Willow's has gaps in its wall lines
with unknown cells behind them, which the simulated rays hit; half of a demo's built walls lie on such cells). On the
true map's raster (each of its cells looks up the built grid's cell under its centre):

- precision: of the cells the built grid calls occupied, the share with a true wall cell within `tolerance` cells
  (a wall drawn where there is none, doubled or smeared, counts against it);
- recall: of the true wall cells the robots could have seen (within `tolerance` cells of a cell the built grid calls
  free: the walls bordering explored space), the share with a built occupied cell within `tolerance` cells.

The built grid's unknown cells count as neither.
"""
import os

import numpy as np
import yaml
from PIL import Image


def load_map(yaml_path):
    """(occupied, free, resolution, origin_xy) of a map_server map; row 0 of the arrays is the map's lowest y."""
    with open(yaml_path) as f:
        meta = yaml.safe_load(f)
    image = meta["image"]
    if not os.path.isabs(image):
        image = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), image)
    pixels = np.asarray(Image.open(image).convert("L"), dtype=float)[::-1, :]
    p = pixels / 255.0 if meta.get("negate", 0) else (255.0 - pixels) / 255.0  # occupancy probability
    occupied = p > float(meta.get("occupied_thresh", 0.65))
    free = p < float(meta.get("free_thresh", 0.196))
    origin = meta.get("origin", [0.0, 0.0, 0.0])
    if abs(float(origin[2])) > 1e-9:
        raise ValueError("%s: a rotated map origin is not supported" % yaml_path)
    return occupied, free, float(meta["resolution"]), (float(origin[0]), float(origin[1]))


def dilate(mask, cells):
    """Cells within `cells` (Chebyshev distance) of a set cell."""
    out = mask.copy()
    h, w = mask.shape
    for dy in range(-cells, cells + 1):
        for dx in range(-cells, cells + 1):
            if dx == 0 and dy == 0:
                continue
            src = mask[max(0, -dy):h - max(0, dy), max(0, -dx):w - max(0, dx)]
            out[max(0, dy):h - max(0, -dy), max(0, dx):w - max(0, -dx)] |= src
    return out


def resample(mask, resolution, origin, shape, to_resolution, to_origin):
    """The mask looked up at the centres of a raster of `shape` cells of to_resolution at to_origin (False outside)."""
    ys = to_origin[1] + (np.arange(shape[0]) + 0.5) * to_resolution
    xs = to_origin[0] + (np.arange(shape[1]) + 0.5) * to_resolution
    iy = np.floor((ys - origin[1]) / resolution).astype(int)
    ix = np.floor((xs - origin[0]) / resolution).astype(int)
    vy = (iy >= 0) & (iy < mask.shape[0])
    vx = (ix >= 0) & (ix < mask.shape[1])
    out = np.zeros(shape, dtype=bool)
    out[np.ix_(vy, vx)] = mask[np.ix_(iy[vy], ix[vx])]
    return out


def true_walls(occupied, free, unknown_is_free=False):
    """The cells a laser can hit: solid cells (occupied; unknown too unless unknown_is_free) beside an open one."""
    open_cells = free | (~occupied & ~free) if unknown_is_free else free
    solid = occupied if unknown_is_free else ~free
    return solid & dilate(open_cells, 1)


def map_quality(built_yaml, truth_yaml, tolerance=1, unknown_is_free=False, hits=None):
    """dict(precision, recall, built_occupied, truth_seen, ...) of the built grid against the true map.

    unknown_is_free: the scenario's key of that name (the simulator's rays pass the true map's unknown cells).
    hits: the map-frame points (n x 2, m) where the robots' scans ended, placed at their true poses: then also
    recall_of_hit_walls, of the true walls a ray really ended on (within one cell), the share the grid has within
    `tolerance` (a wall the rays only passed beside is not counted)."""
    t_occ, t_free, t_res, t_origin = load_map(truth_yaml)
    walls = true_walls(t_occ, t_free, unknown_is_free)
    b_occ, b_free, b_res, b_origin = load_map(built_yaml)
    occ = resample(b_occ, b_res, b_origin, walls.shape, t_res, t_origin)
    free = resample(b_free, b_res, b_origin, walls.shape, t_res, t_origin)
    # Built cells outside the true map's raster cannot be right.
    outside = int(b_occ.sum()) - int(occ.sum()) if b_res == t_res else 0
    near_truth = dilate(walls, tolerance)
    true_hits = int((occ & near_truth).sum())
    built = int(occ.sum()) + max(0, outside)
    seen = walls & dilate(free, tolerance)
    found = int((seen & dilate(occ, tolerance)).sum())
    out = {"precision": true_hits / built if built else float("nan"),
           "recall": found / int(seen.sum()) if seen.any() else float("nan"),
           "built_occupied_cells": built, "true_occupied_seen_cells": int(seen.sum()),
           "tolerance_cells": tolerance, "resolution_m": t_res}
    if hits is not None:
        hit = np.zeros_like(walls)
        h = np.asarray(hits, dtype=float).reshape(-1, 2)
        ix = np.floor((h[:, 0] - t_origin[0]) / t_res).astype(int)
        iy = np.floor((h[:, 1] - t_origin[1]) / t_res).astype(int)
        ok = (ix >= 0) & (ix < walls.shape[1]) & (iy >= 0) & (iy < walls.shape[0])
        hit[iy[ok], ix[ok]] = True
        hit_walls = walls & dilate(hit, 1)
        out["true_walls_hit_cells"] = int(hit_walls.sum())
        out["recall_of_hit_walls"] = (int((hit_walls & dilate(occ, tolerance)).sum()) / int(hit_walls.sum())
                                      if hit_walls.any() else float("nan"))
    return out
