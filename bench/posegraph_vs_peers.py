"""Our pose-graph back end (optimize_g2o) against g2o (Gauss-Newton and Levenberg-Marquardt), GTSAM (LM) and Ceres
(LM), all run in this one run on the same graphs from each file's initial guess.

chi2 is computed here, in g2o's EDGE_SE2 convention (error = t2v(Z^-1 (Xi^-1 Xj)), weighted by the file's
information matrix), by the same code for every result, so all are compared on one scale. Times are the
optimisation alone (file parsing and graph construction excluded), best of --repeat runs:
- ours: optimize_g2o's own timer (C++), best of --repeat optimisations in its process (--repeat), default options
  (LM from the linear initialisation) and --method gn;
- g2o: g2o-python's SparseOptimizer.optimize (C++; the wheel's linear solver is Eigen's sparse Cholesky, it has no
  CHOLMOD), stopped like ours when an iteration gains less than 1e-9 of chi2;
- GTSAM: LevenbergMarquardtOptimizer.optimize (C++);
- Ceres: pyceres.solve with SPARSE_NORMAL_CHOLESKY. Its residuals are Python callbacks (pyceres has no SE(2)
  factor), so its time is not Ceres's and is reported for completeness only; its chi2 is a fair figure.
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

import numpy as np

import g2o
import gtsam
import pyceres

MAX_ITERATIONS = 100
GAIN_THRESHOLD = 1e-9  # relative chi2 decrease at which every optimiser here stops (our default tolerance)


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


def edge_error(xi, xj, z):
    ci, si = math.cos(xi[2]), math.sin(xi[2])
    dx, dy = xj[0] - xi[0], xj[1] - xi[1]
    lx, ly = ci * dx + si * dy - z[0], -si * dx + ci * dy - z[1]
    cz, sz = math.cos(z[2]), math.sin(z[2])
    a = xj[2] - xi[2] - z[2]
    return np.array([cz * lx + sz * ly, -sz * lx + cz * ly, math.atan2(math.sin(a), math.cos(a))])


def chi2(vertices, edges):
    s = 0.0
    for i, j, z, info in edges:
        e = edge_error(vertices[i], vertices[j], z)
        s += float(e @ info @ e)
    return s


def best_of(repeat, run):
    """run() -> (seconds, vertices, iterations); the fastest of `repeat` runs."""
    best = None
    for _ in range(repeat):
        r = run()
        if best is None or r[0] < best[0]:
            best = r
    return best


def run_ours(binary, path, repeat, method):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "out.g2o")

        args = [binary, path, "--output", out, "--repeat", str(repeat)] + (["--method", method] if method else [])
        r = json.loads(subprocess.run(args, check=True, stdout=subprocess.PIPE, text=True).stdout)
        return r["time_s"], read_g2o(out)[0], r["iterations"]


def run_g2o(vertices, edges, repeat, method):
    def once():
        opt = g2o.SparseOptimizer()
        solver = g2o.BlockSolverSE2(g2o.LinearSolverEigenSE2())
        opt.set_algorithm(g2o.OptimizationAlgorithmGaussNewton(solver) if method == "gn"
                          else g2o.OptimizationAlgorithmLevenberg(solver))
        vx = {}
        for k, (x, y, t) in vertices.items():
            v = g2o.VertexSE2()
            v.set_id(k)
            v.set_estimate(g2o.SE2(x, y, t))
            opt.add_vertex(v)
            vx[k] = v
        vx[min(vertices)].set_fixed(True)
        for i, j, z, info in edges:
            e = g2o.EdgeSE2()
            e.set_vertex(0, vx[i])
            e.set_vertex(1, vx[j])
            e.set_measurement(g2o.SE2(*z))
            e.set_information(info)
            opt.add_edge(e)
        stop = g2o.SparseOptimizerTerminateAction()
        stop.set_gain_threshold(GAIN_THRESHOLD)
        stop.set_max_iterations(MAX_ITERATIONS)
        opt.add_post_iteration_action(stop)
        opt.initialize_optimization()
        t0 = time.perf_counter()
        iterations = opt.optimize(MAX_ITERATIONS)
        t = time.perf_counter() - t0
        out = {k: tuple(v.estimate().vector()) for k, v in vx.items()}
        return t, out, iterations
    return best_of(repeat, once)


def run_gtsam(vertices, edges, repeat):
    graph, initial = gtsam.NonlinearFactorGraph(), gtsam.Values()
    for k, (x, y, t) in vertices.items():
        initial.insert(k, gtsam.Pose2(x, y, t))
    for i, j, z, info in edges:
        graph.add(gtsam.BetweenFactorPose2(i, j, gtsam.Pose2(*z), gtsam.noiseModel.Gaussian.Information(info)))
    first = min(vertices)
    graph.add(gtsam.PriorFactorPose2(first, initial.atPose2(first), gtsam.noiseModel.Diagonal.Sigmas(np.array([1e-6, 1e-6, 1e-8]))))

    def once():
        params = gtsam.LevenbergMarquardtParams()
        params.setMaxIterations(MAX_ITERATIONS)
        params.setRelativeErrorTol(GAIN_THRESHOLD)
        opt = gtsam.LevenbergMarquardtOptimizer(graph, initial, params)
        t0 = time.perf_counter()
        res = opt.optimize()
        t = time.perf_counter() - t0
        return t, {k: (res.atPose2(k).x(), res.atPose2(k).y(), res.atPose2(k).theta()) for k in vertices}, opt.iterations()
    try:
        return best_of(repeat, once)
    except RuntimeError as e:  # GTSAM throws on indeterminant systems
        print("posegraph_vs_peers: GTSAM failed: %s" % e, file=sys.stderr)
        return None


class Se2EdgeCost(pyceres.CostFunction):
    """g2o's EDGE_SE2 residual, whitened by the Cholesky factor of the information matrix, analytic Jacobians."""

    def __init__(self, z, info):
        super().__init__()
        self.set_num_residuals(3)
        self.set_parameter_block_sizes([3, 3])
        self.z = z
        self.sqrt_info = np.linalg.cholesky(info).T  # sqrt_info^T sqrt_info = info
        self.rz_t = np.array([[math.cos(z[2]), math.sin(z[2])], [-math.sin(z[2]), math.cos(z[2])]])

    def Evaluate(self, parameters, residuals, jacobians):  # noqa: N802 (Ceres's name)
        xi, xj = parameters
        residuals[:] = self.sqrt_info @ edge_error(xi, xj, self.z)
        if jacobians is not None:
            ci, si = math.cos(xi[2]), math.sin(xi[2])
            dx, dy = xj[0] - xi[0], xj[1] - xi[1]
            a = self.rz_t @ np.array([[ci, si], [-si, ci]])
            ji, jj = np.zeros((3, 3)), np.zeros((3, 3))
            ji[:2, :2], ji[:2, 2], ji[2, 2] = -a, self.rz_t @ np.array([-si * dx + ci * dy, -ci * dx - si * dy]), -1.0
            jj[:2, :2], jj[2, 2] = a, 1.0
            if jacobians[0] is not None:
                jacobians[0][:] = (self.sqrt_info @ ji).ravel()
            if jacobians[1] is not None:
                jacobians[1][:] = (self.sqrt_info @ jj).ravel()
        return True


def run_ceres(vertices, edges, repeat):
    def once():
        x = {k: np.array(v, dtype=float) for k, v in vertices.items()}
        problem = pyceres.Problem()
        costs = [Se2EdgeCost(z, info) for _, _, z, info in edges]  # kept alive for the solve
        for (i, j, _, _), c in zip(edges, costs):
            problem.add_residual_block(c, None, [x[i], x[j]])
        problem.set_parameter_block_constant(x[min(vertices)])
        o = pyceres.SolverOptions()
        o.linear_solver_type = pyceres.LinearSolverType.SPARSE_NORMAL_CHOLESKY
        o.max_num_iterations = MAX_ITERATIONS
        o.function_tolerance = GAIN_THRESHOLD
        summary = pyceres.SolverSummary()
        t0 = time.perf_counter()
        pyceres.solve(o, problem, summary)
        t = time.perf_counter() - t0
        return t, {k: tuple(v) for k, v in x.items()}, summary.num_successful_steps + summary.num_unsuccessful_steps
    return best_of(repeat, once)


PEERS = ("ours", "ours_gn", "g2o_gn", "g2o_lm", "gtsam_lm", "ceres_lm")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("graphs", nargs="*")
    ap.add_argument("--ours", required=True, help="path of optimize_g2o")
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data", "posegraph"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-ceres", action="store_true", help="skip Ceres (its Python residuals take seconds per graph)")
    a = ap.parse_args()
    graphs = a.graphs or sorted(glob.glob(os.path.join(a.data, "*.g2o")))
    if not graphs:
        print("posegraph_vs_peers: no graphs given and none in %s (the shared data is not part of a user's clone)" % a.data, file=sys.stderr)
        return 2
    rows = []
    print("chi2 (g2o convention) and optimisation time in s, best of %d; ratio = our time / g2o GN's" % a.repeat)
    print("%-16s %6s %6s | %-18s | %-18s | %-18s | %-18s | %-18s | %-18s | %5s" % (
        "graph", "poses", "edges", "ours (LM)", "ours GN", "g2o GN", "g2o LM", "GTSAM LM", "Ceres LM (py)", "ratio"))
    for path in graphs:
        name = os.path.splitext(os.path.basename(path))[0]
        vertices, edges = read_g2o(path)
        runs = {
            "ours": run_ours(a.ours, path, a.repeat, None),
            "ours_gn": run_ours(a.ours, path, a.repeat, "gn"),
            "g2o_gn": run_g2o(vertices, edges, a.repeat, "gn"),
            "g2o_lm": run_g2o(vertices, edges, a.repeat, "lm"),
            "gtsam_lm": run_gtsam(vertices, edges, a.repeat),
            "ceres_lm": None if a.no_ceres else run_ceres(vertices, edges, 1),
        }
        row = {"name": name, "poses": len(vertices), "edges": len(edges), "initial_chi2": chi2(vertices, edges)}
        cells = []
        for peer in PEERS:
            r = runs[peer]
            if r is None:
                row[peer] = None
                cells.append("%-18s" % "-")
                continue
            c = chi2(r[1], edges)
            row[peer] = {"chi2": c, "time_s": r[0], "iterations": r[2]}
            cells.append("%11.4f %6.3f" % (c, r[0]))
        best_peer = min(row[p]["chi2"] for p in PEERS[2:] if row[p])
        row["best_peer_chi2"] = best_peer
        row["time_ratio_vs_g2o_gn"] = row["ours"]["time_s"] / row["g2o_gn"]["time_s"]
        rows.append(row)
        print("%-16s %6d %6d | %s | %5.2f" % (name, len(vertices), len(edges), " | ".join(cells), row["time_ratio_vs_g2o_gn"]))
    print(json.dumps({"graphs": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
