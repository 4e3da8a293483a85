#!/usr/bin/env python3
"""Trains the Zerg slip classifier (thesis 3.3): a C4.5-style decision tree (entropy splits) on the wheel-speed
differences of labelled encoder samples, and exports it as YAML for rescue_slam::SlipClassifier.

  train_slip_classifier.py --train TRAIN.csv --out slip_tree.yaml [--max-depth 5] [--min-leaf 20]

TRAIN.csv comes from `slip_dataset` (rescue_sim): the six situations of thesis Table 3.1 with ground-truth slip.
Features (SPEC 3.2, rescue_slam::slipFeatures): |dv_left|, |dv_right|, |dv_front|, |dv_rear| (m/s) with
dv_left = v_LF - v_LR, dv_right = v_RF - v_RR, dv_front = v_LF - v_RF, dv_rear = v_LR - v_RR, and the same four
divided by max(|mean v|, 0.05 m/s), on wheel speeds averaged over the last 5 samples. A sample is labelled slip when
the simulator says so: the wheels' mean travel is off the body's by more than 5 % (rescue_sim's wheel-ground
contact model, its slip_threshold). Needs scikit-learn (python3-sklearn, installed by `make setup`).
"""
import argparse
import csv
import datetime
import sys

import numpy as np
from sklearn.tree import DecisionTreeClassifier

FEATURES = ["abs_dv_left", "abs_dv_right", "abs_dv_front", "abs_dv_rear",
            "rel_dv_left", "rel_dv_right", "rel_dv_front", "rel_dv_rear"]


def features(v):
    """v: (n, 4) wheel speeds LF, RF, LR, RR. Must equal rescue_slam::slipFeatures."""
    d = np.stack([v[:, 0] - v[:, 2], v[:, 1] - v[:, 3], v[:, 0] - v[:, 1], v[:, 2] - v[:, 3]], axis=1)
    a = np.abs(d)
    scale = np.maximum(np.abs(v.mean(axis=1)), 0.05)[:, None]
    return np.concatenate([a, a / scale], axis=1)


SPEED_WINDOW = 5      # encoder samples averaged (rescue_slam::SlipClassifierOptions::speed_window)


def windowed(rows, v, k=SPEED_WINDOW):
    """Moving average over the last k samples of the same run, as SlipClassifier::update does."""
    out = np.zeros_like(v)
    runs = [r["run"] for r in rows]
    for i in range(len(v)):
        j = i
        while j > i - k + 1 and j > 0 and runs[j - 1] == runs[i]:
            j -= 1
        out[i] = v[j:i + 1].mean(axis=0)
    return out


def load(path):
    """Rows, moving-averaged wheel speeds and labels (the simulator's ground-truth `slipping`)."""
    rows = list(csv.DictReader(open(path)))
    v = np.array([[float(r[k]) for k in ("v_lf", "v_rf", "v_lr", "v_rr")] for r in rows])
    y = np.array([int(r["slipping"] == "1") for r in rows])
    return rows, windowed(rows, v), y


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--train", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--max-depth", type=int, default=5)
    ap.add_argument("--min-leaf", type=int, default=20)
    a = ap.parse_args()
    _, v, y = load(a.train)
    x = features(v)
    tree = DecisionTreeClassifier(criterion="entropy", max_depth=a.max_depth, min_samples_leaf=a.min_leaf,
                                  class_weight="balanced", random_state=0).fit(x, y)
    t = tree.tree_
    with open(a.out, "w") as f:
        f.write("# Zerg slip classifier (thesis 3.3): decision tree over wheel-speed differences.\n")
        f.write("# Written by rescue_slam/scripts/train_slip_classifier.py from %s on %s (%d samples, depth %d,\n"
                "# %d leaves, training accuracy %.3f). Do not edit by hand; retrain instead.\n" % (
                    a.train.split("/")[-1], datetime.date.today().isoformat(), len(y), tree.get_depth(),
                    tree.get_n_leaves(), tree.score(x, y)))
        f.write("features: [%s]\n" % ", ".join(FEATURES))
        f.write("classes: [normal, slip]\n")
        f.write("# node: [feature index (-1 = leaf), threshold, left child (feature <= threshold), right child, class]\n")
        f.write("nodes:\n")
        for i in range(t.node_count):
            leaf = t.children_left[i] == -1
            cls = int(np.argmax(t.value[i][0]))
            f.write("  - [%d, %.6f, %d, %d, %d]\n" % (-1 if leaf else t.feature[i], 0.0 if leaf else t.threshold[i],
                                                      t.children_left[i], t.children_right[i], cls))
    print("train_slip_classifier: %d samples, depth %d, %d leaves, training accuracy %.3f -> %s" % (
        len(y), tree.get_depth(), tree.get_n_leaves(), tree.score(x, y), a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
