#!/usr/bin/env python3
"""Natural frequencies of the example planetary set of Lin & Parker 1999 (J. Vib. Acoust. 121:316),
at zero speed, from the paper's analytical model written out independently of hertz:
3(N + 3) DOFs [x, y, u] of carrier, ring, sun and [zeta, eta, u] of each planet, u = r theta,
stiffness as the Hessian of the potential energy

  V = 1/2 sum_n [k_sp d_sn^2 + k_rp d_rn^2 + k_p (d_zn^2 + d_en^2)]
    + 1/2 sum_{j = c, r, s} [k_j (x_j^2 + y_j^2) + k_ju u_j^2]
  d_sn = -x_s sin(psi_n - a_s) + y_s cos(psi_n - a_s) - zeta_n sin a_s - eta_n cos a_s + u_s + u_n
  d_rn = -x_r sin(psi_n + a_r) + y_r cos(psi_n + a_r) + zeta_n sin a_r - eta_n cos a_r + u_r - u_n
  d_zn = zeta_n - x_c cos psi_n - y_c sin psi_n
  d_en = eta_n + x_c sin psi_n - y_c cos psi_n - u_c,       psi_n = 2 pi (n - 1) / N

Usage: lin_parker_1999.py [N ...] [NAME=VALUE ...]   prints one line per N: the natural
frequencies in Hz above 1 mHz (the rigid rotation left out, as hertz modes counts it apart).
The parameter values are the defaults of models/examples/lin_parker_1999.lua, NAME=VALUE
overrides one (the model's parameter names; radii do not enter: u = r theta).
"""
import sys

import numpy as np

P = dict(m_s=0.4, m_r=2.35, m_c=5.43, m_p=0.66, Ir2_s=0.39, Ir2_r=3.00, Ir2_c=6.29, Ir2_p=0.61,
         k_sp=5e8, k_rp=5e8, k_p=1e8, k_s=1e8, k_r=1e8, k_c=1e8, k_su=0.0, k_ru=1e9, k_cu=0.0,
         pressure_angle_deg=24.6)


def frequencies(N, p=P):
    a = np.radians(p["pressure_angle_deg"])
    n = 3 * (N + 3)
    C, R, S = 0, 3, 6  # carrier, ring, sun blocks
    K = np.zeros((n, n))

    def spring(k, g):
        K[:, :] += k * np.outer(g, g)

    for j, (kt, ku) in ((C, ("k_c", "k_cu")), (R, ("k_r", "k_ru")), (S, ("k_s", "k_su"))):
        for d in range(2):
            g = np.zeros(n); g[j + d] = 1; spring(p[kt], g)
        g = np.zeros(n); g[j + 2] = 1; spring(p[ku], g)
    for i in range(N):
        psi = 2 * np.pi * i / N
        z, e, u = 9 + 3 * i, 10 + 3 * i, 11 + 3 * i
        g = np.zeros(n)  # sun-planet mesh
        g[S], g[S + 1], g[S + 2] = -np.sin(psi - a), np.cos(psi - a), 1
        g[z], g[e], g[u] = -np.sin(a), -np.cos(a), 1
        spring(p["k_sp"], g)
        g = np.zeros(n)  # ring-planet mesh
        g[R], g[R + 1], g[R + 2] = -np.sin(psi + a), np.cos(psi + a), 1
        g[z], g[e], g[u] = np.sin(a), -np.cos(a), -1
        spring(p["k_rp"], g)
        g = np.zeros(n); g[z], g[C], g[C + 1] = 1, -np.cos(psi), -np.sin(psi); spring(p["k_p"], g)
        g = np.zeros(n); g[e], g[C], g[C + 1], g[C + 2] = 1, np.sin(psi), -np.cos(psi), -1; spring(p["k_p"], g)
    m = []
    for s in ("c", "r", "s"):
        m += [p["m_" + s], p["m_" + s], p["Ir2_" + s]]
    m += [p["m_p"], p["m_p"], p["Ir2_p"]] * N
    Mh = np.diag(1 / np.sqrt(m))
    lam = np.linalg.eigvalsh(Mh @ K @ Mh)
    return np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi)


if __name__ == "__main__":
    p = dict(P)
    for a in sys.argv[1:]:
        if "=" in a:
            k, v = a.split("=", 1)
            if k in p:
                p[k] = float(v)
            elif k not in ("rb_s", "rb_r", "rb_p", "r_c", "planets"):
                sys.exit("unknown parameter " + k)
    for N in [int(x) for x in sys.argv[1:] if "=" not in x] or [3, 4, 5]:
        print(N, " ".join("%.2f" % f for f in frequencies(N, p) if f > 1e-3))
