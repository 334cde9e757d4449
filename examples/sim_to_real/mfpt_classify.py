#!/usr/bin/env python3
"""Sim-to-real, the test: a classifier trained only on a hertz sweep labels measured recordings.

    PYTHONPATH=build/python python3 examples/sim_to_real/mfpt_classify.py DATASET [--data DIR]
        [--json OUT] [--centroid]

DATASET is what `hertz sweep examples/sim_to_real/mfpt_sweep.yaml` wrote (inner- and outer-race
faults of the MFPT rig's twin).  Every case and every measured recording (../shared/data/mfpt)
goes through the same hertz.realism feature set; the classifier sees the logarithms of the
envelope line-to-median ratios at fr, 2fr, BPFO, BPFI and their +-fr sidebands, 2BSF, and of
the kurtosis, standardised on the training set, and is a logistic regression (python3-sklearn)
or, without sklearn, the nearest class centroid (numpy).  It is trained on the simulated cases
only and then labels the 14 measured recordings: the confusion matrix is printed.
"""
import argparse
import glob
import json
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
from hertz import realism  # noqa: E402

CLASSES = ["inner", "outer"]
KEYS = ["fr_ratio", "2fr_ratio", "BPFO_ratio", "BPFO-fr_ratio", "BPFO+fr_ratio", "BPFI_ratio",
        "BPFI-fr_ratio", "BPFI+fr_ratio", "2BSF_ratio", "kurtosis"]


def vector(ft):
    return np.log([max(ft[k], 1e-6) for k in KEYS])


def fit_predict(Xtr, ytr, Xte, centroid=False):
    mu, sd = Xtr.mean(0), Xtr.std(0) + 1e-9
    Ztr, Zte = (Xtr - mu) / sd, (Xte - mu) / sd
    try:
        if centroid:
            raise ImportError
        from sklearn.linear_model import LogisticRegression  # Debian: python3-sklearn
    except ImportError:
        cent = np.array([Ztr[ytr == c].mean(0) for c in range(len(CLASSES))])
        return ((Zte[:, None, :] - cent[None]) ** 2).sum(-1).argmin(1), "nearest centroid (numpy)"
    clf = LogisticRegression(C=1.0, max_iter=1000).fit(Ztr, ytr)
    return clf.predict(Zte), "logistic regression (sklearn)"


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("dataset")
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data", "mfpt"))
    ap.add_argument("--json", default=None)
    ap.add_argument("--centroid", action="store_true", help="the numpy nearest-centroid classifier")
    a = ap.parse_args(argv)
    geo = realism.BEARINGS["MFPT"]
    sims = [s for s in realism.load_dataset(a.dataset) if s.info["label"] in CLASSES]
    Xtr = np.array([vector(realism.features(s, geo)) for s in sims])
    ytr = np.array([CLASSES.index(s.info["label"]) for s in sims])
    files = sorted(glob.glob(os.path.join(a.data, "*", "*RaceFault_vload_*.mat")))
    if not files:
        print("mfpt_classify: no MFPT recordings under %s" % a.data)
        return 2
    reals = [realism.load(f) for f in files]
    Xte = np.array([vector(realism.features(r, geo)) for r in reals])
    yte = np.array([CLASSES.index(r.info["label"]) for r in reals])
    pred, how = fit_predict(Xtr, ytr, Xte, a.centroid)
    conf = np.zeros((2, 2), int)
    for t, p in zip(yte, pred):
        conf[t, p] += 1
    right = int(np.trace(conf))
    print("trained on %d simulated cases (%s), tested on %d MFPT recordings: %d right"
          % (len(ytr), how, len(yte), right))
    print("confusion (rows: true, columns: predicted)   inner  outer")
    for c in range(2):
        print("  %-40s %5d  %5d" % (CLASSES[c], conf[c, 0], conf[c, 1]))
    for r, t, p in zip(reals, yte, pred):
        if t != p:
            print("  wrong: %s (%s, %g lbf) called %s" % (r.name, CLASSES[t], r.info["load_lbf"], CLASSES[p]))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"train": int(len(ytr)), "test": int(len(yte)), "right": right,
                       "confusion": conf.tolist(), "classifier": how,
                       "predicted": {r.name: CLASSES[p] for r, p in zip(reals, pred)}}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
