/*
 * pin.c — planar point-to-centre spring-damper: a point fixed in body A, at radius r and angle phi
 * from A's centre and turning with A's rotation, tied to the centre of body B (physics.md 13.2).
 * A planet's bearing on its carrier pin, a coupling with an offset, an eccentric mass are made
 * from it.
 *
 *     d = (qB - qA) - r [e(phi + thA) - e(phi)],   e(a) = (cos a, sin a)
 *     F = k d + c d',   d' = (vB - vA) - r thA' e'(phi + thA),   e'(a) = (-sin a, cos a)
 *     B gets -F, A gets +F, A's rotation gets the torque r e'(phi + thA) . F
 *
 * d is measured from the nominal layout (d = 0 when nothing has moved), exact for any rotation of
 * A, so the energy 1/2 k |d|^2 is conserved by an undamped model whatever A's speed.
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_A, P_TURN, P_B, P_RADIUS, P_ANGLE, P_K, P_C, NPARAM };

static const hze_param params[NPARAM] = {
    [P_A] = {"a", HZE_BODY, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
             "body that holds the point (x, y), or ground", NULL, 0},
    [P_TURN] = {"turn", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                "rotation that turns the point about A's centre (e.g. the carrier's theta); "
                "omitted: fixed", NULL, 0},
    [P_B] = {"b", HZE_BODY, "", 0, 0, 0, HZE_REQUIRED, NULL,
             "body whose centre is tied to the point (x, y)", NULL, 0},
    [P_RADIUS] = {"radius", HZE_REAL, "m", 0, 0, HUGE_VAL, 0, NULL,
                  "distance r of the point from A's centre", NULL, 0},
    [P_ANGLE] = {"angle", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "angle phi of the point at zero rotation", NULL, 0},
    [P_K] = {"k", HZE_REAL, "N/m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
             "stiffness (isotropic, in the plane)", NULL, 0},
    [P_C] = {"c", HZE_REAL, "N*s/m", 0, 0, HUGE_VAL, 0, NULL, "viscous damping", NULL, 0},
};

typedef struct pin {
  int xa, ya, th, xb, yb; /* local DOFs; -1 for ground / no rotation */
  int nloc;
  double r, phi, k, c;
} pin;

static double at(const double* x, int i) { return i >= 0 ? x[i] : 0.0; }

static int declare(hze_build* b, void** impl) {
  pin* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->xa = hze_bind_dof(b, P_A, "x", HZE_FORCED);
  s->ya = hze_bind_dof(b, P_A, "y", HZE_FORCED);
  s->th = hze_bind_dof(b, P_TURN, NULL, HZE_FORCED);
  s->xb = hze_bind_dof(b, P_B, "x", HZE_FORCED);
  s->yb = hze_bind_dof(b, P_B, "y", HZE_FORCED);
  if (s->xa == -2 || s->ya == -2 || s->th == -2 || s->xb < 0 || s->yb < 0) return 1;
  if (s->th >= 0 && hze_dof_kind_of(b, s->th) != HZE_ANGLE)
    return hze_fail(b, P_TURN, "must be a rotation");
  if (s->xb == s->xa) return hze_fail(b, P_B, "is the same body as 'a'");
  s->r = hze_real(b, P_RADIUS);
  s->phi = hze_real(b, P_ANGLE);
  s->k = hze_real(b, P_K);
  s->c = hze_real(b, P_C);
  int n = 0;
  const int all[5] = {s->xa, s->ya, s->th, s->xb, s->yb};
  for (int i = 0; i < 5; i++)
    if (all[i] + 1 > n) n = all[i] + 1;
  s->nloc = n;
  hze_output(b, "fx", "N");
  hze_output(b, "fy", "N");
  hze_output(b, "force", "N");
  hze_output(b, "deflection", "m");
  return 0;
}

typedef struct pin_state {
  double d[2], dd[2], F[2];
  double e[2], ep[2]; /* e(phi + th), e'(phi + th) */
  double w;           /* th' */
} pin_state;

static void evaluate(const pin* s, const hze_eval* ev, pin_state* p) {
  double th = at(ev->q, s->th);
  p->w = at(ev->v, s->th);
  p->e[0] = cos(s->phi + th);
  p->e[1] = sin(s->phi + th);
  p->ep[0] = -p->e[1];
  p->ep[1] = p->e[0];
  double e0[2] = {cos(s->phi), sin(s->phi)};
  p->d[0] = ev->q[s->xb] - at(ev->q, s->xa) - s->r * (p->e[0] - e0[0]);
  p->d[1] = ev->q[s->yb] - at(ev->q, s->ya) - s->r * (p->e[1] - e0[1]);
  p->dd[0] = ev->v[s->xb] - at(ev->v, s->xa) - s->r * p->w * p->ep[0];
  p->dd[1] = ev->v[s->yb] - at(ev->v, s->ya) - s->r * p->w * p->ep[1];
  for (int i = 0; i < 2; i++) p->F[i] = s->k * p->d[i] + s->c * p->dd[i];
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const pin* s = impl;
  pin_state p;
  evaluate(s, ev, &p);
  f[s->xb] -= p.F[0];
  f[s->yb] -= p.F[1];
  if (s->xa >= 0) f[s->xa] += p.F[0];
  if (s->ya >= 0) f[s->ya] += p.F[1];
  if (s->th >= 0) f[s->th] += s->r * (p.ep[0] * p.F[0] + p.ep[1] * p.F[1]);
}

/* f = -G^T F with G = d d / d q: columns xb, yb: I; xa, ya: -I; th: -r e'.  Only G's th column
 * depends on q (d(-r e')/d th = r e), and d' = G v. */
static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const pin* s = impl;
  pin_state p;
  evaluate(s, ev, &p);
  const int n = s->nloc;
  const int idx[5] = {s->xa, s->ya, s->th, s->xb, s->yb};
  double G[2][5] = {{-1, 0, -s->r * p.ep[0], 1, 0}, {0, -1, -s->r * p.ep[1], 0, 1}};
  double dGth[2] = {s->r * p.e[0], s->r * p.e[1]}; /* d G[:, th] / d th */
  for (int a = 0; a < 5; a++) {
    if (idx[a] < 0) continue;
    for (int bb = 0; bb < 5; bb++) {
      if (idx[bb] < 0) continue;
      double jq = 0, jv = 0;
      for (int i = 0; i < 2; i++) {
        /* dF_i/dq_b = k G_ib + c (d G_i,th / d q_b) th' */
        double dFq = s->k * G[i][bb] + (bb == 2 ? s->c * dGth[i] * p.w : 0.0);
        jq -= G[i][a] * dFq;
        jv -= G[i][a] * s->c * G[i][bb];
        if (a == 2 && bb == 2) jq -= dGth[i] * p.F[i];
      }
      jac->dfdq[idx[a] * n + idx[bb]] += jq;
      jac->dfdv[idx[a] * n + idx[bb]] += jv;
    }
  }
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const pin* s = impl;
  pin_state p;
  evaluate(s, ev, &p);
  out[0] = p.F[0];
  out[1] = p.F[1];
  out[2] = hypot(p.F[0], p.F[1]);
  out[3] = hypot(p.d[0], p.d[1]);
}

static double energy(const void* impl, const hze_eval* ev) {
  const pin* s = impl;
  pin_state p;
  evaluate(s, ev, &p);
  return 0.5 * s->k * (p.d[0] * p.d[0] + p.d[1] * p.d[1]);
}

static void destroy(void* impl) { free(impl); }

const hze_type hze_pin_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "pin",
    .doc =
        "Planar spring-damper from a point of body A (radius, angle, turning with A's rotation) "
        "to the centre of body B: planet pins, offset couplings.",
    .params = params,
    .nparam = NPARAM,
    .flags = HZE_TYPE_CARRIES,
    .declare = declare,
    .destroy = destroy,
    .forces = forces,
    .jacobian = jacobian,
    .outputs = outputs,
    .energy = energy,
};
