#!/usr/bin/env python3
"""A random sweep over every shipped model: does any legitimate case get lost?

Draws N cases (default 504) spread over the shipped models, each case's parameters drawn
independently over the ranges the models document (`hertz params MODEL`: speeds, loads, defects
and their sizes, slip, unbalance, misalignment, bearing presets and types, planets), writes each
case as a one-case sweep file and runs it with `hertz sweep` (short records: it is a check, not a
dataset).  A case is lost when `hertz sweep` fails or its manifest row is not `ok`.  Prints the
counts per model (cases, ok, lost, with a recovery from a failed step) and the lost cases' sweep
files and messages; exits 1 when a case is lost.

    scripts/random_sweep.py [--hertz build/hertz] [--cases 504] [--seed 1] [--jobs 2]
                            [--models bearing_rig,gearbox_24dof,...] [--keep DIR]

Standard library only; deterministic for a given --seed.  Not a timed test and not in ctest
(docs/datasets.md, "A random sweep that loses nothing").
"""
import argparse
import concurrent.futures as cf
import csv
import os
import random
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def u(r, lo, hi):
    return r.uniform(lo, hi)


# Each model: its file and a function drawing one case's --set overrides.  The ranges are the
# documented ones (the parameters' docs, physics.md, the paper's tables) or, where a parameter
# documents only a minimum, a realistic span around its default.
def rig(r):
    btype = r.choice(["ball", "roller"])
    s = {
        "bearing": r.choice(["6205", "6207", "6304", "6207-cat", "6304-cat", "MFPT"]) if btype == "ball"
        else r.choice(["NU205", "NU206", "NU207", "NU304"]),
        "bearing_type": btype,
        "speed_rpm": u(r, 300, 3600),
        "radial_load_N": u(r, 100, 5000),
        "defect": r.choice(["none", "outer", "inner", "ball"]),
        "defect_width_mm": u(r, 0.1, 1.0),
        "defect_depth_mm": u(r, 0.1, 1.0),
        "defect_angle_deg": u(r, -120, -60),
        "defect_profile": r.choice(["rect", "halfsine", "step", "edge"]),
        "clearance_um": u(r, 0, 30),
        "slip": u(r, 0, 0.03),
        "seed": r.randrange(1, 2**31 - 1),
        "unbalance_g_mm": u(r, 0, 200),
        "misalignment_um": u(r, 0, 100),
        "speed_fluctuation": u(r, 0, 0.05),
        "speed_fluctuation_hz": u(r, 0.5, 5),
        "casing_mode_hz": r.choice([0, u(r, 2000, 6000)]),
        "sensor_resonance_hz": r.choice([0, u(r, 20000, 30000)]),
        "antialias_hz": r.choice([0, 4800]),
    }
    if btype == "ball":  # the measured-bearing options (ball bearings only)
        s.update({"eccentricity_um": r.choice([0, u(r, 0, 8)]), "waviness_um": r.choice([0, u(r, 0.05, 1)]),
                  "race_curvature": r.choice([0, 1]), "housing_mass_kg": u(r, 0.5, 8),
                  "mount_k": 10 ** u(r, 6.5, 9)})
    if r.random() < 0.25:  # the public rig's preset: its own speed from the motor load
        s = {"preset": "cwru_de", "motor_load_hp": u(r, 0, 3), "defect": s["defect"],
             "defect_width_mm": r.choice([0.1778, 0.3556, 0.5334]), "slip": s["slip"],
             "seed": s["seed"], "unbalance_g_mm": s["unbalance_g_mm"],
             "misalignment_um": s["misalignment_um"]}
    elif r.random() < 0.2:  # the MFPT rig's preset: its load in lbf, its own bearing options
        s = {"preset": "mfpt", "radial_load_lbf": u(r, 0, 300), "defect": s["defect"],
             "defect_width_mm": u(r, 0.3, 0.8), "seed": s["seed"]}
    return s


def gearbox(r):
    return {
        "speed_rpm": u(r, 500, 3000),
        "load_Nm": u(r, 20, 70),  # the paper's range
        "defect": r.choice(["none", "outer", "inner", "ball"]),
        "defect_bearing": r.randint(1, 4),
        "defect_width_mm": u(r, 0.1, 1.0),
        "defect_depth_mm": u(r, 0.1, 1.0),
        "defect_profile": r.choice(["rect", "halfsine"]),
        "spall": r.choice(["false", "true"]),
        "spall_width_mm": u(r, 5, 25),
        "spall_depth_mm": u(r, 0.2, 1.0),
        "spall_length_mm": u(r, 0.5, 2),
        "bearing_type": r.choice(["ball", "roller"]),
        "unbalance_g_mm": u(r, 0, 200),
        "misalignment_um": u(r, 0, 100),
        "slip": u(r, 0, 0.03),
        "seed": r.randrange(1, 2**31 - 1),
    }


def planetary(r):
    return {
        "planets": r.randint(3, 5),
        "speed_rpm": u(r, 500, 3000),
        "load_Nm": u(r, 20, 300),
        "fault": r.choice(["none", "sun_spall", "planet_spall", "ring_spall",
                           "planet_bearing_outer", "planet_bearing_inner"]),
        "spall_width_mm": u(r, 2, 12),
        "bearing_type": r.choice(["ball", "roller"]),
        "unbalance_g_mm": u(r, 0, 200),
        "misalignment_um": u(r, 0, 100),
        "slip": u(r, 0, 0.03),
        "seed": r.randrange(1, 2**31 - 1),
    }


def two_stage(r):
    return {
        "speed_rpm": r.choice([1, -1]) * u(r, 500, 3000),
        "load_Nm": u(r, 10, 100),
        "defect": r.choice(["none", "outer", "inner", "ball"]),
        "defect_bearing": r.randint(1, 6),
        "defect_width_mm": u(r, 0.1, 1.0),
        "defect_depth_mm": u(r, 0.1, 1.0),
        "spall": r.choice(["false", "true"]),
        "spall_gear": r.randint(1, 4),
        "spall_width_mm": u(r, 2, 10),
        "layout_deg": u(r, -180, 180),
        "stage2_angle_deg": u(r, 30, 150),
        "backlash_um": u(r, 20, 100),
        "bearing_type": r.choice(["ball", "roller"]),
        "unbalance_g_mm": u(r, 0, 200),
        "misalignment_um": u(r, 0, 100),
        "slip": u(r, 0, 0.03),
        "seed": r.randrange(1, 2**31 - 1),
    }


def gear_pair(r):
    return {
        "speed_rpm": u(r, 500, 3000),
        "load_Nm": u(r, 10, 70),
        "spall": r.choice(["false", "true"]),
        "spall_width_mm": u(r, 5, 25),
        "spall_depth_mm": u(r, 0.2, 1.0),
        "spall_length_mm": u(r, 0.5, 2),
        "mesh_zeta": u(r, 0.02, 0.1),
        "backlash_um": r.choice([-1, u(r, 20, 100)]),
    }


def lin_parker(r):
    return {"planets": r.randint(3, 5), "k_sp": u(r, 2e8, 8e8), "k_rp": u(r, 2e8, 8e8),
            "pressure_angle_deg": u(r, 22, 26)}


def two_mass(r):
    return {"mass": u(r, 0.1, 10), "k": u(r, 1e3, 1e6), "c": u(r, 0, 20), "x0_mm": u(r, -2, 2)}


MODELS = [  # name, file, draw, share of the cases
    ("bearing_rig", "models/bearing_rig.lua", rig, 5),
    ("gearbox_24dof", "models/gearbox_24dof.lua", gearbox, 4),
    ("two_stage", "models/two_stage.lua", two_stage, 3),
    ("planetary", "models/planetary.lua", planetary, 3),
    ("gear_pair", "models/examples/gear_pair.lua", gear_pair, 2),
    ("lin_parker_1999", "models/examples/lin_parker_1999.lua", lin_parker, 1),
    ("two_mass", "models/examples/two_mass.lua", two_mass, 1),
]


def yaml_value(v):
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, int):
        return str(v)
    return '"%s"' % v  # the generator's own words: no quote or backslash in them


def write_case(path, model_file, sets, sim):
    with open(path, "w", encoding="utf-8") as f:
        f.write("model: %s\n" % os.path.join(ROOT, model_file))
        f.write("set: {%s}\n" % ", ".join("%s: %s" % (k, yaml_value(v)) for k, v in sets.items()))
        f.write("sim: {settle: %g, duration: %g, fs: %g}\n" % sim)


def run_case(hertz, yaml_path, out_dir):
    p = subprocess.run([hertz, "sweep", yaml_path, "--out", out_dir, "--jobs", "1"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    rows = []
    man = os.path.join(out_dir, "manifest.csv")
    if os.path.exists(man):
        with open(man, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    ok = p.returncode == 0 and len(rows) == 1 and rows[0].get("status") == "ok"
    rec = int(rows[0].get("recoveries") or 0) if rows and rows[0].get("recoveries") else 0
    msg = "" if ok else (rows[0].get("message") if rows and rows[0].get("message")
                         else (p.stderr.strip().splitlines() or ["rc %d" % p.returncode])[-1])
    return ok, rec, msg


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hertz", default=os.path.join(ROOT, "build", "hertz"))
    ap.add_argument("--cases", type=int, default=504)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--models", default="", help="comma-separated names (default: all)")
    ap.add_argument("--settle", type=float, default=0.05)
    ap.add_argument("--duration", type=float, default=0.1)
    ap.add_argument("--fs", type=float, default=10000)
    ap.add_argument("--keep", default="", help="keep the sweep files and datasets in this folder")
    a = ap.parse_args()
    if a.cases < 1 or a.jobs < 1:
        ap.error("--cases and --jobs must be >= 1")
    chosen = [m for m in MODELS if not a.models or m[0] in a.models.split(",")]
    if not chosen:
        ap.error("no model among: " + ", ".join(m[0] for m in MODELS))
    total_share = sum(m[3] for m in chosen)
    r = random.Random(a.seed)
    work = a.keep or tempfile.mkdtemp(prefix="hertz_random_sweep_")
    os.makedirs(work, exist_ok=True)
    cases = []
    for name, model_file, draw, share in chosen:
        n = max(1, round(a.cases * share / total_share))
        for i in range(n):
            y = os.path.join(work, "%s_%04d.yaml" % (name, i))
            write_case(y, model_file, draw(r), (a.settle, a.duration, a.fs))
            cases.append((name, y, os.path.join(work, "%s_%04d" % (name, i))))
    print("random sweep: %d cases over %d models (seed %d, %g s + %g s settling at %g Hz), "
          "%d jobs" % (len(cases), len(chosen), a.seed, a.duration, a.settle, a.fs, a.jobs),
          flush=True)
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        results = list(ex.map(lambda c: run_case(a.hertz, c[1], c[2]), cases))
    lost_total = 0
    print("%-16s %6s %6s %6s %10s" % ("model", "cases", "ok", "lost", "recovered"))
    for name, _, _, _ in chosen:
        rs = [(c, res) for c, res in zip(cases, results) if c[0] == name]
        lost = [(c, res) for c, res in rs if not res[0]]
        lost_total += len(lost)
        print("%-16s %6d %6d %6d %10d" % (name, len(rs), len(rs) - len(lost), len(lost),
                                          sum(1 for _, res in rs if res[1] > 0)))
    for (name, y, _), (ok, rec, msg) in zip(cases, results):
        if not ok:
            with open(y, encoding="utf-8") as f:
                sets = [l.strip() for l in f if l.startswith("set:")]
            print("lost: %s: %s\n  %s" % (os.path.basename(y), msg, sets[0] if sets else ""))
    print("total: %d cases, %d lost" % (len(cases), lost_total))
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if lost_total else 0


if __name__ == "__main__":
    sys.exit(main())
