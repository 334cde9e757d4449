/*
 * prescribed_speed.c — an algebraic constraint that holds one DOF at a given speed,
 *     g = v - (speed + accel * t) = 0,
 * with the multiplier lambda as the generalized force (torque) the drive must supply.  The
 * idealised "shaft turns at exactly N rpm" drive.  Needs IDA (--solver ida).
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_DOF, P_SPEED, P_ACCEL, NPARAM };

static const hze_param params[NPARAM] = {
    [P_DOF] = {"dof", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "the DOF held at speed"},
    [P_SPEED] = {"speed", HZE_REAL, "rad/s or m/s", 0, -HUGE_VAL, HUGE_VAL, HZE_REQUIRED, NULL,
                 "speed at t = 0 (use rpm())"},
    [P_ACCEL] = {"accel", HZE_REAL, "rad/s^2 or m/s^2", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "constant acceleration of the prescribed speed (run-up)"},
};

typedef struct prescribed {
  int dof;
  double w0, a;
} prescribed;

static int declare(hze_build* b, void** impl) {
  prescribed* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->dof = hze_bind_dof(b, P_DOF, NULL, HZE_FORCED);
  if (s->dof < 0) return 1;
  s->w0 = hze_real(b, P_SPEED);
  s->a = hze_real(b, P_ACCEL);
  hze_constraint(b);
  hze_output(b, "force", hze_dof_kind_of(b, s->dof) == HZE_ANGLE ? "N*m" : "N");
  return 0;
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  const prescribed* s = impl;
  f[s->dof] += ev->lambda[0];
  g[0] = ev->v[s->dof] - (s->w0 + s->a * ev->t);
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  (void)ev, (void)impl;
  jac->dfdl[0] = 1.0; /* d f / d lambda */
  jac->dgdv[0] = 1.0; /* d g / d v */
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  (void)impl;
  out[0] = ev->lambda ? ev->lambda[0] : 0.0;
}

const hze_type hze_prescribed_speed_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "prescribed_speed",
    .doc = "Algebraic constraint holding a DOF at a prescribed speed; its multiplier is the drive torque.",
    .params = params,
    .nparam = NPARAM,
    .declare = declare,
    .destroy = free,
    .forces = forces,
    .jacobian = jacobian,
    .outputs = outputs,
};
