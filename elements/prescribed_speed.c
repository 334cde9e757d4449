/*
 * prescribed_speed.c — an algebraic constraint that holds one DOF at a given speed,
 *     g = v - (speed + accel * t) = 0,
 * with the multiplier lambda as the generalized force (torque) the drive must supply.  The
 * idealised "shaft turns at exactly N rpm" drive.  Needs IDA (--solver ida).
 * A speed fluctuation (physics.md 12.4) modulates it: (speed + accel t)(1 + depth sin(2 pi f t + phase)).
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_DOF, P_SPEED, P_ACCEL, P_DEPTH, P_FREQ, P_PHASE, NPARAM };

static const hze_param params[NPARAM] = {
    [P_DOF] = {"dof", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "the DOF held at speed", NULL, 0},
    [P_SPEED] = {"speed", HZE_REAL, "rad/s or m/s", 0, -HUGE_VAL, HUGE_VAL, HZE_REQUIRED, NULL,
                 "speed at t = 0 (use rpm())", NULL, 0},
    [P_ACCEL] = {"accel", HZE_REAL, "rad/s^2 or m/s^2", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "constant acceleration of the prescribed speed (run-up)", NULL, 0},
    [P_DEPTH] = {"depth", HZE_REAL, "", 0, 0, 1, HZE_MAX_EXCLUSIVE, NULL,
                 "depth of a sinusoidal speed modulation (fraction)", NULL, 0},
    [P_FREQ] = {"frequency", HZE_REAL, "Hz", 0, 0, HUGE_VAL, 0, NULL, "modulation frequency", NULL, 0},
    [P_PHASE] = {"phase", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL, "modulation phase", NULL, 0},
};

typedef struct prescribed {
  int dof;
  double w0, a;
  double depth, wm, ph;
  int torque; /* on a rotation, the multiplier also as output "torque" */
} prescribed;

static int declare(hze_build* b, void** impl) {
  prescribed* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->dof = hze_bind_dof(b, P_DOF, NULL, HZE_FORCED);
  if (s->dof < 0) return 1;
  s->w0 = hze_real(b, P_SPEED);
  s->a = hze_real(b, P_ACCEL);
  s->depth = hze_real(b, P_DEPTH);
  s->wm = 2.0 * M_PI * hze_real(b, P_FREQ);
  s->ph = hze_real(b, P_PHASE);
  hze_constraint(b);
  s->torque = hze_dof_kind_of(b, s->dof) == HZE_ANGLE; /* "force" stays, "torque" names it */
  hze_output(b, "force", s->torque ? "N*m" : "N");
  if (s->torque) hze_output(b, "torque", "N*m");
  return 0;
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  const prescribed* s = impl;
  f[s->dof] += ev->lambda[0];
  double w = s->w0 + s->a * ev->t;
  if (s->depth > 0) w *= 1.0 + s->depth * sin(s->wm * ev->t + s->ph);
  g[0] = ev->v[s->dof] - w;
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  (void)ev, (void)impl;
  jac->dfdl[0] = 1.0; /* d f / d lambda */
  jac->dgdv[0] = 1.0; /* d g / d v */
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const prescribed* s = impl;
  out[0] = ev->lambda ? ev->lambda[0] : 0.0;
  if (s->torque) out[1] = out[0];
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
