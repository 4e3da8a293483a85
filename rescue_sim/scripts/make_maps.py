#!/usr/bin/env python3
"""Builds the simulator's maps (committed under maps/) from public data, so that a user's clone needs no download.

  willow.png         the Willow Garage office (real laser map, 58 x 47 m; 1222 m^2 free, like the thesis's 1240 m^2 map)
  willow_medium.png  a 40 x 26 m part of it with 585 m^2 free (the thesis's 589 m^2 map)
  willow_small.png   a 36 x 14 m part around the corridor loop with 264 m^2 free (the thesis's 263 m^2 map)
  city_blocks.png    a 300 x 200 m synthetic outdoor area of city blocks and rubble (for long loop-free routes)

Source: ros-planning/navigation_tutorials @115e46ec, navigation_stage/stage_config/maps/willow-full-0.05.pgm (BSD),
read from ../shared/data/maps/ros_map_server/ (use --data to point elsewhere). Pixels are reduced to three values
(free 254, occupied 0, unknown 205) and the border of every map is closed with a wall.
"""
import argparse
import os
import sys

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "maps")
FREE, OCC, UNKNOWN = 254, 0, 205


def write(name, img, resolution, note):
    img = img.copy()
    img[0, :] = img[-1, :] = OCC
    img[:, 0] = img[:, -1] = OCC
    cv2.imwrite(os.path.join(OUT, name + ".png"), img, [cv2.IMWRITE_PNG_COMPRESSION, 9])
    free = (img == FREE).sum() * resolution * resolution
    with open(os.path.join(OUT, name + ".yaml"), "w") as f:
        f.write("# %s\n# %d x %d cells at %.2f m: %.1f x %.1f m, %.0f m^2 free. Made by scripts/make_maps.py.\n"
                % (note, img.shape[1], img.shape[0], resolution, img.shape[1] * resolution, img.shape[0] * resolution, free))
        f.write("image: %s.png\nresolution: %.3f\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
                % (name, resolution))
    print("%-14s %5d x %-5d %7.0f m^2 free" % (name, img.shape[1], img.shape[0], free))


def three_levels(raw, speckle=3):
    """Free / occupied / unknown; occupied specks of fewer than `speckle` pixels inside free space (laser noise in the
    recorded map, not furniture) become free."""
    out = np.full(raw.shape, UNKNOWN, np.uint8)
    out[raw >= 250] = FREE
    out[raw <= 100] = OCC
    n, lab, stats, _ = cv2.connectedComponentsWithStats((out == OCC).astype(np.uint8), connectivity=8)
    small = np.where(stats[:, cv2.CC_STAT_AREA] < speckle)[0]
    small = small[small > 0]
    out[np.isin(lab, small)] = FREE
    return out


def crop(img, x0, y0_from_top, w, h, res=0.05):
    r0, c0 = int(y0_from_top / res), int(x0 / res)
    return img[r0:r0 + int(h / res), c0:c0 + int(w / res)]


def city_blocks(seed=11, res=0.1, width=300.0, height=200.0):
    rng = np.random.RandomState(seed)
    w, h = int(width / res), int(height / res)
    img = np.full((h, w), FREE, np.uint8)
    street = 10.0
    y = street
    while y < height - street:
        bh = rng.uniform(25, 45)
        x = street
        while x < width - street:
            bw = rng.uniform(25, 55)
            x1, y1 = min(x + bw, width - street), min(y + bh, height - street)
            if x1 - x > 8 and y1 - y > 8:
                # A building: solid block, some collapsed into a smaller footprint.
                shrink = rng.uniform(0, 4) if rng.rand() < 0.3 else 0.0
                cv2.rectangle(img, (int((x + shrink) / res), int((y + shrink) / res)),
                              (int((x1 - shrink) / res), int((y1 - shrink) / res)), OCC, -1)
            x = x1 + street
        y += bh + street
    # Rubble: small debris scattered over the streets.
    for _ in range(400):
        cx, cy, r = rng.uniform(0, width), rng.uniform(0, height), rng.uniform(0.2, 0.8)
        cv2.circle(img, (int(cx / res), int(cy / res)), max(1, int(r / res)), OCC, -1)
    return img


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=os.path.join(HERE, "..", "..", "..", "shared", "data"),
                    help="the shared data folder (default: ../shared/data beside the repository)")
    a = ap.parse_args()
    src = os.path.join(a.data, "maps", "ros_map_server", "willow-full-0.05.pgm")
    if not os.path.exists(src):
        print("make_maps: %s not found (pass --data)" % src, file=sys.stderr)
        return 2
    os.makedirs(OUT, exist_ok=True)
    willow = three_levels(cv2.imread(src, cv2.IMREAD_GRAYSCALE))
    write("willow", willow, 0.05, "Willow Garage office, real laser map (navigation_tutorials, BSD)")
    # Crops whose free area matches the thesis's maps and whose corridors stay connected at a robot's clearance.
    write("willow_medium", crop(willow, 12, 12, 40, 26), 0.05, "Middle part of the Willow Garage map (x 12..52 m, y 9.25..35.25 m)")
    write("willow_small", crop(willow, 16, 28, 36, 14), 0.05, "The corridor loop of the Willow Garage map (x 16..52 m, y 5.25..19.25 m)")
    write("city_blocks", city_blocks(), 0.1, "Synthetic city blocks with rubble (seed 11)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
