/*
 * unbalance.c — a rotating unbalance (physics.md 12.2): a mass m at radius e on a rotor whose
 * angle is a rotation DOF pushes the body that carries it with the centrifugal force
 *     F = m e w^2 (cos(theta + phase), sin(theta + phase)),   w = d(theta)/dt,
 * rotating with the shaft (the angular-acceleration term m e w' (sin, -cos) is left out: it is
 * zero at steady speed and the element sees no accelerations).  With no `shaft`, the rotor turns
 * at the constant `speed`.
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_BODY, P_SHAFT, P_SPEED, P_ME, P_PHASE, NPARAM };

static const hze_param params[NPARAM] = {
    [P_BODY] = {"body", HZE_BODY, "", 0, 0, 0, HZE_REQUIRED, NULL,
                "the body (x, y) the rotor pushes", NULL, 0},
    [P_SHAFT] = {"shaft", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                 "the rotation carrying the unbalance; omitted: the rotor turns at `speed`", NULL, 0},
    [P_SPEED] = {"speed", HZE_REAL, "rad/s", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "rotor speed when no `shaft` DOF is given", NULL, 0},
    [P_ME] = {"unbalance", HZE_REAL, "kg*m", 0, 0, HUGE_VAL, HZE_REQUIRED, NULL,
              "mass times eccentricity m e (1 g mm = 1e-6 kg m)", NULL, 0},
    [P_PHASE] = {"phase", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "angle of the heavy spot at theta = 0", NULL, 0},
};

typedef struct unbalance {
  int x, y, th, nloc;
  double me, phase, speed;
} unbalance;

static int declare(hze_build* b, void** impl) {
  unbalance* s = calloc(1, sizeof *s);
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
  s->me = hze_real(b, P_ME);
  s->phase = hze_real(b, P_PHASE);
  s->speed = hze_real(b, P_SPEED);
  hze_output(b, "fx", "N");
  hze_output(b, "fy", "N");
  return 0;
}

static void angle(const unbalance* s, const hze_eval* ev, double* a, double* w) {
  *a = (s->th >= 0 ? ev->q[s->th] : s->speed * ev->t) + s->phase;
  *w = s->th >= 0 ? ev->v[s->th] : s->speed;
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const unbalance* s = impl;
  double a, w;
  angle(s, ev, &a, &w);
  f[s->x] += s->me * w * w * cos(a);
  f[s->y] += s->me * w * w * sin(a);
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const unbalance* s = impl;
  if (s->th < 0) return;
  int n = s->nloc;
  double a, w;
  angle(s, ev, &a, &w);
  double c = cos(a), sn = sin(a);
  jac->dfdq[s->x * n + s->th] += -s->me * w * w * sn;
  jac->dfdq[s->y * n + s->th] += s->me * w * w * c;
  jac->dfdv[s->x * n + s->th] += 2 * s->me * w * c;
  jac->dfdv[s->y * n + s->th] += 2 * s->me * w * sn;
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const unbalance* s = impl;
  double a, w;
  angle(s, ev, &a, &w);
  out[0] = s->me * w * w * cos(a);
  out[1] = s->me * w * w * sin(a);
}

const hze_type hze_unbalance_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "unbalance",
    .doc =
        "Rotating unbalance: the centrifugal force m e w^2 of a heavy spot, turning with a "
        "rotation DOF, on a body's x and y.",
    .params = params,
    .nparam = NPARAM,
    .declare = declare,
    .destroy = free,
    .forces = forces,
    .jacobian = jacobian,
    .outputs = outputs,
};
