"""Victim detection on scenes rendered by the simulator (bag-replay style): the MRF must beat the SVM baseline on
held-out folds, with bounds a broken extractor, graph or learner would exceed."""
import json
import os
import subprocess
import tempfile

DATASET = os.environ["VICTIM_DATASET"]  # rescue_sim's victim_dataset
EVAL = os.environ["VICTIM_EVAL"]
MODEL = os.environ["VICTIM_MODEL"]


def run_eval(data):
    out = subprocess.run([EVAL, "--data", data, "--model", MODEL, "--json"], check=True, capture_output=True,
                         text=True).stdout
    return out, json.loads(out.strip().splitlines()[-1])


def test_mrf_beats_svm_on_rendered_scenes():
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "scenes")
        subprocess.run([DATASET, "--out", data, "--scenes", "120", "--seed", "7"], check=True, capture_output=True)
        table, r = run_eval(data)
        print(table)
        assert r["images"] == 120
        assert r["frames"] > 600  # about 9 evidence frames per scene
        assert r["mrf_error_pct"] < 20.0
        assert r["mrf_error_pct"] < r["svm_error_pct"]
        assert r["mrf_fake_alarm_pct"] < r["svm_fake_alarm_pct"]
        assert r["mrf_human_alarm_pct"] > 80.0


def test_not_a_dataset_is_refused_with_the_reason():
    with tempfile.TemporaryDirectory() as tmp:
        p = subprocess.run([EVAL, "--data", tmp, "--model", MODEL], capture_output=True, text=True)
        assert p.returncode == 1
        assert "scenes.csv" in p.stderr
        bad = os.path.join(tmp, "bad.yaml")
        with open(bad, "w") as f:
            f.write("active_edge_types: [warm-fuzzy]\n")
        p = subprocess.run([EVAL, "--data", tmp, "--model", bad], capture_output=True, text=True)
        assert p.returncode == 1
        assert "unknown edge type warm-fuzzy" in p.stderr
