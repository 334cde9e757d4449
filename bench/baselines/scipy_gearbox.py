#!/usr/bin/python3
"""The reference 24-DOF gearbox written the way a careful Python user would, for a speed baseline.

Same equations as models/gearbox_24dof.lua (physics.md 1-5): NumPy-vectorised right-hand side
(the nine balls of each bearing in one array operation), the mesh stiffness table from
`hertz tvms` (interpolated linearly: np.interp), the bearings' contact stiffness and damping from a
hertz sidecar, so both programs integrate the same physics.  Solved with
solve_ivp(method="BDF") — SciPy's counterpart of ode15s in the reference paper (Zeng et al. 2025) —
given the Jacobian's sparsity (it differences the Jacobian with column grouping), and with LSODA.

  scipy_gearbox.py --hertz build/hertz --t-end 0.02 --rtol 1e-6 --method BDF --defect outer --json out.json
"""
import argparse, json, math, os, re, subprocess, sys, tempfile, time
import numpy as np
from scipy.integrate import solve_ivp
from scipy.sparse import lil_matrix

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODEL = os.path.join(ROOT, "models/gearbox_24dof.lua")


def hertz_inputs(hertz, defect):
    """mesh stiffness table and bearing contact constants, from hertz itself"""
    tmp = tempfile.mkdtemp(prefix="scipy-gearbox-")
    subprocess.run([hertz, "tvms", MODEL, "--out", tmp + "/tvms.csv"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    tv = np.genfromtxt(tmp + "/tvms.csv", delimiter=",", names=True)
    subprocess.run([hertz, "run", MODEL, "--set", "defect=" + defect, "--t-end", "0.001", "--settle", "0",
                    "--out", tmp + "/m.csv", "-q"], check=True, stderr=subprocess.DEVNULL)
    side = open(tmp + "/m.csv.yaml").read()
    blocks = {}
    for name in ["bearing1", "bearing3", "mesh"]:
        b = side.split("  %s:" % name)[1]
        blocks[name] = {k: float(v) for k, v in re.findall(r"(\w+): \{value: ([-+.\deE]+)", b.split("\n  bearing")[0])}
    # the operating point hertz starts its runs from (simulation{start = "static"})
    st = json.loads(subprocess.run([hertz, "static", MODEL, "--set", "defect=" + defect, "--json"], check=True,
                                   stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout)["state"]
    names = ["pinion.x", "pinion.y", "pinion.theta", "gear.x", "gear.y", "gear.theta", "motor.theta", "load.theta"]
    names += ["inner%d.%s" % (j, c) for j in range(1, 5) for c in "xy"] + ["outer%d.%s" % (j, c) for j in range(1, 5) for c in "xy"]
    blocks["start"] = np.array([st[k]["q"] for k in names] + [st[k]["v"] for k in names])
    return tv, blocks


def build(tv, blocks, defect, speed_rpm=1500.0, load=20.0):
    # --- parameters (physics.md 5), as in models/gearbox_24dof.lua
    m, z1, z2, a0 = 1.5e-3, 23, 84, math.radians(20)
    rbp, rbg = 0.5 * m * z1 * math.cos(a0), 0.5 * m * z2 * math.cos(a0)
    sa, ca = math.sin(a0), math.cos(a0)
    T2, T1 = load, load * rbp / rbg
    Ks, Cs, Kh, Ch = 8e6, 300.0, 5e6, 100.0
    Kf1, Cf1, Kf2, Cf2, Dm = 1e4, 0.06, 5e4, 1.5, 2.0
    w = speed_rpm * 2 * math.pi / 60
    # DOFs: 0-2 pinion x y th, 3-5 gear x y th, 6 motor th, 7 load th, 8+2j inner j x y, 16+2j outer j x y
    mass = np.array([0.14, 0.14, 3.8e-5, 2.2, 2.2, 4.8e-3, 2e-3, 2e-2] + [0.05] * 4 + [0.10] * 4 + [0.5] * 8)
    n = 24
    # mesh stiffness table over one pinion revolution, and its damping
    kt = np.append(tv["stiffness"], tv["stiffness"][0])
    ang = np.append(tv["pinion_angle"], 2 * math.pi)
    Ip, Ig = 3.8e-5, 4.8e-3
    me = Ip * Ig / (Ip * rbg ** 2 + Ig * rbp ** 2)
    Cm = 2 * 0.07 * math.sqrt(blocks["mesh"]["k_mean"] * me)
    # bearings: 6304 (1, 2) on the pinion, 6207 (3, 4) on the gear
    geo = [(9, 8e-3, 36e-3), (9, 8e-3, 36e-3), (9, 9.2e-3, 53.5e-3), (9, 9.2e-3, 53.5e-3)]
    K = [blocks["bearing1"]["k_contact"]] * 2 + [blocks["bearing3"]["k_contact"]] * 2
    C = [blocks["bearing1"]["c_contact"]] * 2 + [blocks["bearing3"]["c_contact"]] * 2
    half_c = 5e-6
    cage = [0.5 * (1 - db / dm) for _, db, dm in geo]
    offs = 2 * np.pi * np.arange(9) / 9
    # the defect: rect, 0.3 mm x 1 mm on bearing 1 at -110 deg
    rb, hw = 4e-3, 0.15e-3
    drop = min(1e-3, rb - math.sqrt(rb * rb - hw * hw))
    dang = math.radians(-110)
    half_o = 0.3e-3 / (36e-3 + 8e-3)
    half_i = 0.3e-3 / (36e-3 - 8e-3)

    def rhs(t, y):
        q, v = y[:n], y[n:]
        f = np.zeros(n)
        for j in range(4):
            c = 0 if j < 2 else 3
            for ax in range(2):
                i, h = 8 + 2 * j + ax, 16 + 2 * j + ax
                F = Ks * (q[c + ax] - q[i]) + Cs * (v[c + ax] - v[i])
                f[c + ax] -= F
                f[i] += F
                f[h] -= Kh * q[h] + Ch * v[h]
            th = q[2] if j < 2 else q[5]
            phi = cage[j] * th + offs
            cs, sn = np.cos(phi), np.sin(phi)
            dx, dy = q[8 + 2 * j] - q[16 + 2 * j], q[9 + 2 * j] - q[17 + 2 * j]
            dvx, dvy = v[8 + 2 * j] - v[16 + 2 * j], v[9 + 2 * j] - v[17 + 2 * j]
            delta = dx * cs + dy * sn - half_c
            if j == 0 and defect == "outer":
                off = (phi - dang + np.pi) % (2 * np.pi) - np.pi
                delta -= np.where(np.abs(off) <= half_o, drop, 0.0)
            if j == 0 and defect == "inner":
                off = (phi - dang - th + np.pi) % (2 * np.pi) - np.pi
                delta -= np.where(np.abs(off) <= half_i, drop, 0.0)
            d = np.maximum(delta, 0.0)
            Q = np.where(delta > 0, K[j] * d * np.sqrt(d) + C[j] * (dvx * cs + dvy * sn), 0.0)
            Q = np.maximum(Q, 0.0)
            fx, fy = np.dot(Q, cs), np.dot(Q, sn)
            f[8 + 2 * j] -= fx
            f[9 + 2 * j] -= fy
            f[16 + 2 * j] += fx
            f[17 + 2 * j] += fy
        T = Kf1 * (q[6] - q[2]) + Cf1 * (v[6] - v[2])
        f[6] -= T
        f[2] += T
        T = Kf2 * (q[5] - q[7]) + Cf2 * (v[5] - v[7])
        f[5] -= T
        f[7] += T
        f[6] += T1 + Dm * (w - v[6])
        f[7] += T2
        delta = (q[0] - q[3]) * sa + (q[1] - q[4]) * ca + rbp * q[2] + rbg * q[5]
        rate = (v[0] - v[3]) * sa + (v[1] - v[4]) * ca + rbp * v[2] + rbg * v[5]
        Fm = 0.0
        if delta > 0:
            Fm = max(np.interp(q[2] % (2 * np.pi), ang, kt) * delta + Cm * rate, 0.0)
        f[0] -= Fm * sa
        f[1] -= Fm * ca
        f[2] -= Fm * rbp
        f[3] += Fm * sa
        f[4] += Fm * ca
        f[5] -= Fm * rbg
        return np.concatenate([v, f / mass])

    # the Jacobian's sparsity: q' = v, and each force's dependencies
    S = lil_matrix((2 * n, 2 * n))
    for i in range(n):
        S[i, n + i] = 1
    groups = [[0, 1, 2, 3, 4, 5], [6, 2], [5, 7]]
    for j in range(4):
        c = [0, 1, 2] if j < 2 else [3, 4, 5]
        groups.append([c[0], c[1], c[2], 8 + 2 * j, 9 + 2 * j, 16 + 2 * j, 17 + 2 * j])
    for g in groups:
        for a in g:
            for b in g:
                S[n + a, b] = 1
                S[n + a, n + b] = 1
    for i in range(n):
        S[n + i, i] = S[n + i, n + i] = 1
    # initial state, as hertz's runs of the Lua model: its static operating point
    y0 = blocks["start"].copy()
    return rhs, S.tocsr(), y0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hertz", default=os.path.join(ROOT, "build/hertz"))
    ap.add_argument("--t-end", type=float, default=0.02)
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--method", default="BDF", choices=["BDF", "LSODA", "Radau"])
    ap.add_argument("--defect", default="outer", choices=["none", "outer", "inner"])
    ap.add_argument("--fs", type=float, default=20000)
    ap.add_argument("--json")
    a = ap.parse_args()
    tv, blocks = hertz_inputs(a.hertz, a.defect)
    rhs, S, y0 = build(tv, blocks, a.defect)
    # absolute tolerances as hertz's defaults: rtol x (1e-6 m, 1e-3 rad, 1e-3 m/s, 0.1 rad/s)
    ang = [2, 5, 6, 7]
    atol = np.array([a.rtol * (1e-3 if i in ang else 1e-6) for i in range(24)] +
                    [a.rtol * (1e-1 if i in ang else 1e-3) for i in range(24)])
    t_eval = np.arange(0, int(round(a.t_end * a.fs))) / a.fs
    kw = dict(jac_sparsity=S) if a.method in ("BDF", "Radau") else {}
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0, a.t_end), y0, method=a.method, rtol=a.rtol, atol=atol, t_eval=t_eval, **kw)
    wall = time.perf_counter() - t0
    res = dict(method=a.method, rtol=a.rtol, t_end=a.t_end, defect=a.defect, wall_s=wall, status=int(sol.status),
               message=sol.message, nfev=int(sol.nfev), njev=int(sol.njev), nlu=int(sol.nlu),
               realtime_factor=a.t_end / wall)
    # the sensor: housing 1's y acceleration, from the right-hand side at each sample
    if sol.status == 0:
        acc = np.array([rhs(t, sol.y[:, k])[24 + 17] for k, t in enumerate(sol.t)])
        res["sensor_rms"] = float(np.std(acc))
        res["sensor"] = acc.tolist()
    print("scipy %s rtol %g, %g s simulated: %.2f s wall (x%.4f real time), %d RHS, %d Jacobians, %d LU" %
          (a.method, a.rtol, a.t_end, wall, a.t_end / wall, sol.nfev, sol.njev, sol.nlu), file=sys.stderr)
    if a.json:
        json.dump(res, open(a.json, "w"))
    return 0 if sol.status == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
