/*
 * motor.c — a drive with a torque-speed slope, T = T0 + Dm (omega_ref - omega)  (physics.md 4).
 * A constant-torque motor against a constant-torque load leaves the mean speed neutrally
 * stable (it drifts); the slope gives the drive a stiffness in speed, as an induction motor near
 * its operating point has.
 *
 * Speed fluctuation (physics.md 12.4): the reference speed may be modulated,
 * omega_ref (1 + depth sin(2 pi f_m t + phase)), as a drive's speed loop hunting or a supply's
 * fluctuation does; and a torque ripple A sin(n theta + phase_r) at n per revolution of the
 * driven DOF (pole and slot passing; n = 0: A sin(2 pi f_r t + phase_r) at a fixed frequency).
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_DOF, P_TORQUE, P_SLOPE, P_SPEED, P_DEPTH, P_MODF, P_MODPH, P_RIPPLE, P_RORDER, P_RFREQ,
       P_RPHASE, NPARAM };

static const hze_param params[NPARAM] = {
    [P_DOF] = {"dof", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "the driven rotation", NULL, 0},
    [P_TORQUE] = {"torque", HZE_REAL, "N*m", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                  "torque T0 at the reference speed", NULL, 0},
    [P_SLOPE] = {"slope", HZE_REAL, "N*m*s/rad", 0, 0, HUGE_VAL, 0, NULL,
                 "torque drop per unit speed above the reference, Dm", NULL, 0},
    [P_SPEED] = {"speed", HZE_REAL, "rad/s", 0, -HUGE_VAL, HUGE_VAL, HZE_REQUIRED, NULL,
                 "reference speed omega_ref (use rpm())", NULL, 0},
    [P_DEPTH] = {"speed_depth", HZE_REAL, "", 0, 0, 1, HZE_MAX_EXCLUSIVE, NULL,
                 "depth of a sinusoidal modulation of the reference speed (fraction)", NULL, 0},
    [P_MODF] = {"speed_frequency", HZE_REAL, "Hz", 0, 0, HUGE_VAL, 0, NULL, "its frequency", NULL, 0},
    [P_MODPH] = {"speed_phase", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL, "its phase", NULL, 0},
    [P_RIPPLE] = {"ripple", HZE_REAL, "N*m", 0, 0, HUGE_VAL, 0, NULL, "torque ripple amplitude A", NULL, 0},
    [P_RORDER] = {"ripple_order", HZE_REAL, "", 0, 0, 1000, 0, NULL,
                  "ripple cycles per revolution of the driven DOF (0: use ripple_frequency)", NULL, 0},
    [P_RFREQ] = {"ripple_frequency", HZE_REAL, "Hz", 0, 0, HUGE_VAL, 0, NULL,
                 "ripple frequency when ripple_order = 0", NULL, 0},
    [P_RPHASE] = {"ripple_phase", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL, "ripple phase", NULL, 0},
};

typedef struct motor {
  int dof;
  double t0, dm, w;
  double depth, wm, phm;            /* speed modulation, 2 pi f_m */
  double ripple, order, wr, phr;    /* torque ripple */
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
  s->depth = hze_real(b, P_DEPTH);
  s->wm = 2.0 * M_PI * hze_real(b, P_MODF);
  s->phm = hze_real(b, P_MODPH);
  s->ripple = hze_real(b, P_RIPPLE);
  s->order = hze_real(b, P_RORDER);
  s->wr = 2.0 * M_PI * hze_real(b, P_RFREQ);
  s->phr = hze_real(b, P_RPHASE);
  hze_output(b, "torque", "N*m");
  return 0;
}

static double torque(const motor* s, const hze_eval* ev) {
  double w = s->w;
  if (s->depth > 0) w *= 1.0 + s->depth * sin(s->wm * ev->t + s->phm);
  double T = s->t0 + s->dm * (w - ev->v[s->dof]);
  if (s->ripple > 0)
    T += s->ripple * sin(s->order > 0 ? s->order * ev->q[s->dof] + s->phr : s->wr * ev->t + s->phr);
  return T;
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const motor* s = impl;
  f[s->dof] += torque(s, ev);
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const motor* s = impl;
  jac->dfdv[0] -= s->dm; /* one local DOF */
  if (s->ripple > 0 && s->order > 0)
    jac->dfdq[0] += s->ripple * s->order * cos(s->order * ev->q[s->dof] + s->phr);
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
