/*
 * misalignment.c — the reaction of a flexible coupling to a parallel misalignment (physics.md
 * 9.3).  A coupling of radial stiffness k between two shafts offset by D along the direction
 * beta pushes the driven shaft's body with
 *     F = k D (cos beta, sin beta) [s0 + r1 cos(theta + phi1) + r2 cos(2 theta + phi2)]
 * — a steady side load (s0 = 1, or 0 with `steady = false`) and a coupling stiffness that varies
 * once and twice per revolution (Redmond's cyclic coupling stiffness), the twice-per-revolution
 * part dominant as Xu & Marangoni found for parallel misalignment.  A force source: it adds no
 * stiffness to the body.  With no `shaft`, the shaft turns at the constant `speed`.
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_BODY, P_SHAFT, P_SPEED, P_OFFSET, P_K, P_DIR, P_R1, P_R2, P_PH1, P_PH2, P_STEADY, NPARAM };

static const hze_param params[NPARAM] = {
    [P_BODY] = {"body", HZE_BODY, "", 0, 0, 0, HZE_REQUIRED, NULL,
                "the driven shaft's body (x, y)", NULL, 0},
    [P_SHAFT] = {"shaft", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                 "the rotation of the coupling; omitted: it turns at `speed`", NULL, 0},
    [P_SPEED] = {"speed", HZE_REAL, "rad/s", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "shaft speed when no `shaft` DOF is given", NULL, 0},
    [P_OFFSET] = {"offset", HZE_REAL, "m", 0, 0, 0.1, HZE_REQUIRED, NULL, "parallel offset D", NULL, 0},
    [P_K] = {"stiffness", HZE_REAL, "N/m", 1e6, 0, HUGE_VAL, 0, NULL,
             "radial stiffness of the coupling k", NULL, 0},
    [P_DIR] = {"direction", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
               "direction of the offset from the x axis", NULL, 0},
    [P_R1] = {"ratio_1x", HZE_REAL, "", 0.25, 0, 10, 0, NULL,
              "once-per-revolution part of the coupling stiffness, relative to k", NULL, 0},
    [P_R2] = {"ratio_2x", HZE_REAL, "", 0.5, 0, 10, 0, NULL,
              "twice-per-revolution part, relative to k", NULL, 0},
    [P_PH1] = {"phase_1x", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
               "phase of the 1x part", NULL, 0},
    [P_PH2] = {"phase_2x", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
               "phase of the 2x part", NULL, 0},
    [P_STEADY] = {"steady", HZE_BOOL, "", 1, 0, 1, 0, NULL, "include the steady side load k D", NULL, 0},
};

typedef struct misalign {
  int x, y, th, nloc;
  double f0, cx, cy, r1, r2, ph1, ph2, s0, speed;
} misalign;

static int declare(hze_build* b, void** impl) {
  misalign* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->x = hze_bind_dof(b, P_BODY, "x", HZE_FORCED);
  s->y = hze_bind_dof(b, P_BODY, "y", HZE_FORCED);
  s->th = hze_bind_dof(b, P_SHAFT, NULL, HZE_READ);
  if (s->x < 0 || s->y < 0 || s->th == -2) return 1;
  if (s->th >= 0 && hze_dof_kind_of(b, s->th) != HZE_ANGLE)
    return hze_fail(b, P_SHAFT, "must be a rotation");
  if (hze_dof_kind_of(b, s->x) != HZE_DISPLACEMENT || hze_dof_kind_of(b, s->y) != HZE_DISPLACEMENT)
    return hze_fail(b, P_BODY, "its x and y must be translations");
  s->nloc = 2 + (s->th >= 0);
  s->f0 = hze_real(b, P_K) * hze_real(b, P_OFFSET);
  s->cx = cos(hze_real(b, P_DIR));
  s->cy = sin(hze_real(b, P_DIR));
  s->r1 = hze_real(b, P_R1);
  s->r2 = hze_real(b, P_R2);
  s->ph1 = hze_real(b, P_PH1);
  s->ph2 = hze_real(b, P_PH2);
  s->s0 = hze_bool(b, P_STEADY) ? 1.0 : 0.0;
  s->speed = hze_real(b, P_SPEED);
  hze_output(b, "force", "N");
  return 0;
}

/* magnitude along the offset, and its derivative with respect to the shaft angle */
static double magnitude(const misalign* s, const hze_eval* ev, double* dth) {
  double th = s->th >= 0 ? ev->q[s->th] : s->speed * ev->t;
  *dth = -s->f0 * (s->r1 * sin(th + s->ph1) + 2.0 * s->r2 * sin(2.0 * th + s->ph2));
  return s->f0 * (s->s0 + s->r1 * cos(th + s->ph1) + s->r2 * cos(2.0 * th + s->ph2));
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const misalign* s = impl;
  double d, m = magnitude(s, ev, &d);
  f[s->x] += m * s->cx;
  f[s->y] += m * s->cy;
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const misalign* s = impl;
  if (s->th < 0) return;
  double d;
  magnitude(s, ev, &d);
  jac->dfdq[s->x * s->nloc + s->th] += d * s->cx;
  jac->dfdq[s->y * s->nloc + s->th] += d * s->cy;
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  double d;
  out[0] = magnitude(impl, ev, &d);
}

const hze_type hze_misalignment_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "misalignment",
    .doc =
        "Parallel shaft misalignment through a flexible coupling: a steady side load k D and "
        "its 1x and 2x fluctuation along the offset (2x dominant).",
    .params = params,
    .nparam = NPARAM,
    .declare = declare,
    .destroy = free,
    .forces = forces,
    .jacobian = jacobian,
    .outputs = outputs,
};
