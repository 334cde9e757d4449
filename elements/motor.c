/*
 * motor.c — a drive with a torque-speed slope, T = T0 + Dm (omega_ref - omega)  (physics.md 4).
 * A constant-torque motor against a constant-torque load leaves the mean speed neutrally
 * stable (it drifts); the slope gives the drive a stiffness in speed, as an induction motor near
 * its operating point has.
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_DOF, P_TORQUE, P_SLOPE, P_SPEED, NPARAM };

static const hze_param params[NPARAM] = {
    [P_DOF] = {"dof", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "the driven rotation"},
    [P_TORQUE] = {"torque", HZE_REAL, "N*m", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                  "torque T0 at the reference speed"},
    [P_SLOPE] = {"slope", HZE_REAL, "N*m*s/rad", 0, 0, HUGE_VAL, 0, NULL,
                 "torque drop per unit speed above the reference, Dm"},
    [P_SPEED] = {"speed", HZE_REAL, "rad/s", 0, -HUGE_VAL, HUGE_VAL, HZE_REQUIRED, NULL,
                 "reference speed omega_ref (use rpm())"},
};

typedef struct motor {
  int dof;
  double t0, dm, w;
} motor;

static int declare(hze_build* b, void** impl) {
  motor* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->dof = hze_bind_dof(b, P_DOF, NULL, HZE_FORCED);
  if (s->dof < 0) return 1;
  if (hze_dof_kind_of(b, s->dof) != HZE_ANGLE) return hze_fail(b, P_DOF, "must be a rotation");
  s->t0 = hze_real(b, P_TORQUE);
  s->dm = hze_real(b, P_SLOPE);
  s->w = hze_real(b, P_SPEED);
  hze_output(b, "torque", "N*m");
  return 0;
}

static double torque(const motor* s, const hze_eval* ev) { return s->t0 + s->dm * (s->w - ev->v[s->dof]); }

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const motor* s = impl;
  f[s->dof] += torque(s, ev);
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  (void)ev;
  const motor* s = impl;
  jac->dfdv[0] -= s->dm; /* one local DOF */
}

static void outputs(const void* impl, const hze_eval* ev, double* out) { out[0] = torque(impl, ev); }

const hze_type hze_motor_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "motor",
    .doc = "Drive torque with a linear torque-speed slope around a reference speed.",
    .params = params,
    .nparam = NPARAM,
    .declare = declare,
    .destroy = free,
    .forces = forces,
    .jacobian = jacobian,
    .outputs = outputs,
};
