"""Side-by-side run of optimize_g2o (ours) and GTSAM's Levenberg-Marquardt from each file's initial guess.

chi2 is computed here, in g2o's EDGE_SE2 convention (error = t2v(Z^-1 (Xi^-1 Xj)), weighted by the file's
information matrix), by the same code for both results, so the two are compared on one scale. Times are the
optimisation alone (file parsing excluded), best of --repeat runs.
"""
import argparse
import glob
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import gtsam
import numpy as np

# Best final chi2 that any of GTSAM 4.3, Ceres 2.6 or g2o reached from the file's guess on this machine (issue 5).
BEST_PEER = {"CSAIL": 40.5551, "M3500": 137.9130, "MITb": 526.331, "ais2klinik": 172.816, "input_INTEL_g2o": 215.830,
             "intel": 45.0047, "killian": 201.302}


def read_g2o(path):
    vertices, edges = {}, []
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p or p[0].startswith("#"):
                continue
            if p[0] == "VERTEX_SE2":
                vertices[int(p[1])] = tuple(map(float, p[2:5]))
            elif p[0] == "EDGE_SE2":
                v = list(map(float, p[3:12]))
                info = np.array([[v[3], v[4], v[5]], [v[4], v[6], v[7]], [v[5], v[7], v[8]]])
                edges.append((int(p[1]), int(p[2]), v[0:3], info))
    return vertices, edges


def chi2(vertices, edges):
    s = 0.0
    for i, j, z, info in edges:
        xi, xj = vertices[i], vertices[j]
        ci, si = math.cos(xi[2]), math.sin(xi[2])
        dx, dy = xj[0] - xi[0], xj[1] - xi[1]
        lx, ly = ci * dx + si * dy - z[0], -si * dx + ci * dy - z[1]
        cz, sz = math.cos(z[2]), math.sin(z[2])
        e = np.array([cz * lx + sz * ly, -sz * lx + cz * ly, math.atan2(math.sin(xj[2] - xi[2] - z[2]), math.cos(xj[2] - xi[2] - z[2]))])
        s += float(e @ info @ e)
    return s


def run_ours(binary, path, repeat):
    best = None
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "out.g2o")
        for _ in range(repeat):
            r = json.loads(subprocess.run([binary, path, "--output", out], check=True, stdout=subprocess.PIPE, text=True).stdout)
            if best is None or r["time_s"] < best["time_s"]:
                best = r
        vertices, _ = read_g2o(out)
    return best, vertices


def run_gtsam(path, repeat):
    # gtsam.readG2o stops at the first comment line (killian.g2o has two): hand it a copy without them.
    with open(path) as f, tempfile.NamedTemporaryFile("w", suffix=".g2o", delete=False) as clean:
        clean.writelines(l for l in f if not l.lstrip().startswith("#"))
    try:
        graph, initial = gtsam.readG2o(clean.name, False)
    finally:
        os.unlink(clean.name)
    first = min(initial.keys())
    graph.add(gtsam.PriorFactorPose2(first, initial.atPose2(first), gtsam.noiseModel.Diagonal.Sigmas(np.array([1e-6, 1e-6, 1e-8]))))
    best_t, result, iters = None, None, 0
    for _ in range(repeat):
        params = gtsam.LevenbergMarquardtParams()
        params.setMaxIterations(100)
        opt = gtsam.LevenbergMarquardtOptimizer(graph, initial, params)
        t0 = time.perf_counter()
        try:
            res = opt.optimize()
        except RuntimeError as e:  # GTSAM throws on indeterminant systems
            return None, None, 0, str(e)
        t = time.perf_counter() - t0
        if best_t is None or t < best_t:
            best_t, result, iters = t, res, opt.iterations()
    vertices = {k: (result.atPose2(k).x(), result.atPose2(k).y(), result.atPose2(k).theta()) for k in result.keys()}
    return vertices, best_t, iters, ""


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("graphs", nargs="*")
    ap.add_argument("--ours", required=True)
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data", "posegraph"))
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    graphs = a.graphs or sorted(glob.glob(os.path.join(a.data, "*.g2o")))
    if not graphs:
        print("posegraph_vs_gtsam: no graphs given and none in %s (the shared data is not part of a user's clone)" % a.data, file=sys.stderr)
        return 2
    rows = []
    print("%-16s %7s %7s | %12s %5s %8s | %12s %5s %8s | %7s %9s" % ("graph", "poses", "edges", "chi2 ours", "it", "time s",
          "chi2 GTSAM", "it", "time s", "t ratio", "vs best"))
    for path in graphs:
        name = os.path.splitext(os.path.basename(path))[0]
        vertices, edges = read_g2o(path)
        ours, ours_v = run_ours(a.ours, path, a.repeat)
        c_ours = chi2(ours_v, edges)
        g_v, g_t, g_it, err = run_gtsam(path, a.repeat)
        c_g = chi2(g_v, edges) if g_v else float("nan")
        best = BEST_PEER.get(name)
        rel = (c_ours - best) / best if best else float("nan")
        rows.append({"name": name, "poses": len(vertices), "edges": len(edges), "chi2_ours": c_ours, "chi2_gtsam": c_g,
                     "time_ours_s": ours["time_s"], "time_gtsam_s": g_t, "iterations_ours": ours["iterations"],
                     "iterations_gtsam": g_it, "best_peer_chi2": best, "ours_vs_best_peer": rel, "gtsam_error": err})
        print("%-16s %7d %7d | %12.4f %5d %8.3f | %12.4f %5d %8s | %7s %+8.2f%%" % (
            name, len(vertices), len(edges), c_ours, ours["iterations"], ours["time_s"], c_g, g_it,
            "%.3f" % g_t if g_t else "fail", "%.2f" % (ours["time_s"] / g_t) if g_t else "-", 100 * rel if best else float("nan")))
    print(json.dumps({"graphs": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
