#!/usr/bin/env python3
"""Sim-to-real on the MFPT rig: each measured recording against its simulated twin.

    PYTHONPATH=build/python python3 examples/sim_to_real/realism.py [--data DIR] [--build DIR]
        [--figure PNG] [--json OUT] [--t-end S] [--jobs N] [--set KEY=VALUE ...]

For every MFPT recording (../shared/data/mfpt, relative to the repository; 7 inner-race and 7
outer-race faults at 0-300 lbf, 25 Hz) it runs `hertz run models/bearing_rig.lua --set
preset=mfpt` with the same fault, load and speed (everything else at the preset's documented
defaults, or --set), computes hertz.realism's feature set on both the same way, prints them side
by side, counts the recordings whose fr, BPFO and BPFI envelope line ratios, RMS and kurtosis
agree within a factor 2, and draws the overlaid envelope spectra.
"""
import argparse
import concurrent.futures as cf
import glob
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
from hertz import realism  # noqa: E402

AGREE = ["fr_ratio", "BPFO_ratio", "BPFI_ratio", "rms_g", "kurtosis"]
SHOW = ["rms_g", "peak_g", "crest", "kurtosis", "band_lo_hz", "band_hi_hz", "fr_ratio", "2fr_ratio",
        "BPFO_ratio", "BPFO-fr_ratio", "BPFO+fr_ratio", "BPFI_ratio", "BPFI-fr_ratio", "BPFI+fr_ratio",
        "2BSF_ratio", "oct1000_g", "oct4000_g", "oct16000_g"]


def recordings(data):
    files = sorted(glob.glob(os.path.join(data, "*", "*RaceFault_vload_*.mat")))
    out = [realism.load(f) for f in files]
    out.sort(key=lambda s: (s.info["label"], s.info["load_lbf"]))
    return out


def twin(hertz, sig, outdir, t_end, extra, seed):
    label = sig.info["label"]
    path = os.path.join(outdir, "%s_%d.csv" % (label, int(sig.info["load_lbf"])))
    cmd = [hertz, "run", os.path.join(ROOT, "models", "bearing_rig.lua"), "--set", "preset=mfpt",
           "--set", "defect=" + label, "--set", "radial_load_lbf=%g" % sig.info["load_lbf"],
           "--set", "speed_rpm=%g" % (60 * sig.fr), "--set", "seed=%d" % seed,
           "--t-end", "%g" % t_end, "--seed", "%d" % seed, "--out", path, "--quiet"]
    for kv in extra:
        cmd += ["--set", kv]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s: %s" % (" ".join(cmd), r.stderr.strip()))
    return realism.load(path)


def figure(pairs, feats, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    geo = realism.BEARINGS["MFPT"]
    fig, axes = plt.subplots(7, 2, figsize=(12, 17), sharex=True)
    for j, (real, sim) in enumerate(pairs):
        ax = axes[j % 7, j // 7]
        for sig, ft, colour, who in ((real, feats[j][0], "k", "measured"), (sim, feats[j][1], "tab:red", "hertz")):
            f, E = realism.envelope(sig, ft["band_lo_hz"], ft["band_hi_hz"])
            ax.semilogy(f, E / ft["env_median_g"], colour, lw=0.8, alpha=0.85,
                        label="%s, band %.1f-%.1f kHz" % (who, ft["band_lo_hz"] / 1e3, ft["band_hi_hz"] / 1e3))
        for name, order in geo.orders().items():
            if name in ("fr", "BPFO", "BPFI"):
                ax.axvline(order * real.fr, color="tab:blue", lw=0.6, ls=":")
                ax.text(order * real.fr, 0.55, name, fontsize=7, color="tab:blue", ha="center")
        ax.set_xlim(0, 400)
        ax.set_ylim(0.3, 300)
        ax.set_title("%s race, %d lbf" % (real.info["label"], real.info["load_lbf"]), fontsize=9)
        ax.legend(fontsize=6, loc="upper right")
        if j % 7 == 6:
            ax.set_xlabel("envelope frequency (Hz)")
        if j // 7 == 0:
            ax.set_ylabel("amplitude / median")
    fig.suptitle("MFPT recordings (black) and their hertz twins (red): envelope spectra in each "
                 "signal's kurtogram band, over the spectrum's median", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig.savefig(png, dpi=90)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data", "mfpt"))
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--figure", default=None, help="PNG of the overlaid envelope spectra")
    ap.add_argument("--json", default=None, help="write the features and the agreement here")
    ap.add_argument("--t-end", type=float, default=1.1, help="twin run length, s (0.1 s settle: 1 s kept)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE for every twin")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.data):
        print("realism: no MFPT data at %s (see docs/realism.md)" % a.data)
        return 2
    reals = recordings(a.data)
    hertz = os.path.join(a.build, "hertz")
    geo = realism.BEARINGS["MFPT"]
    with tempfile.TemporaryDirectory() as tmp, cf.ThreadPoolExecutor(a.jobs) as ex:
        sims = list(ex.map(lambda js: twin(hertz, js[1], tmp, a.t_end, a.set, 100 + js[0]),
                           enumerate(reals)))
        feats = [(realism.features(r, geo), realism.features(s, geo)) for r, s in zip(reals, sims)]
        if a.figure:
            figure(list(zip(reals, sims)), feats, a.figure)
    agree = {k: 0 for k in AGREE}
    all_ok = 0
    rows = []
    for r, (fr_, fs_) in zip(reals, feats):
        tag = "%s%d" % (r.info["label"][0], r.info["load_lbf"])
        ok = {k: bool(0.5 <= fs_[k] / fr_[k] <= 2.0) for k in AGREE}
        for k in AGREE:
            agree[k] += ok[k]
        all_ok += all(ok.values())
        rows.append({"recording": r.name, "label": r.info["label"], "load_lbf": r.info["load_lbf"],
                     "measured": fr_, "twin": fs_, "within_2x": ok})
        print(realism.table([(tag + " real", fr_), (tag + " twin", fs_)], SHOW))
        print("  within 2x: " + ", ".join("%s %s" % (k, "yes" if v else "NO") for k, v in ok.items()))
        print()
    print("recordings with the feature within a factor 2 of its twin's (of %d):" % len(reals))
    for k in AGREE:
        print("  %-12s %2d" % (k, agree[k]))
    print("  all five    %2d" % all_ok)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"agree": agree, "all_five": all_ok, "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
