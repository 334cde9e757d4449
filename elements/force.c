/*
 * force.c — a prescribed generalized force on one DOF (N on a translation, N*m on a rotation):
 * F(t) = value + amplitude * sin(2 pi frequency t + phase).  A constant torque source is the
 * case amplitude = 0 (physics.md 4: the load T2 of a magnetic powder brake).
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_DOF, P_VALUE, P_AMP, P_FREQ, P_PHASE, NPARAM };

static const hze_param params[NPARAM] = {
    [P_DOF] = {"dof", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "the DOF the force acts on", NULL, 0},
    [P_VALUE] = {"value", HZE_REAL, "N or N*m", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "constant part (positive along the DOF)", NULL, 0},
    [P_AMP] = {"amplitude", HZE_REAL, "N or N*m", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
               "amplitude of a harmonic part", NULL, 0},
    [P_FREQ] = {"frequency", HZE_REAL, "Hz", 0, 0, HUGE_VAL, 0, NULL, "frequency of the harmonic part", NULL, 0},
    [P_PHASE] = {"phase", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL, "phase of the harmonic part", NULL, 0},
};

typedef struct force {
  int dof, torque; /* torque: on a rotation, the same value also as output "torque" */
  double value, amp, omega, phase;
} force;

static int declare(hze_build* b, void** impl) {
  force* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->dof = hze_bind_dof(b, P_DOF, NULL, HZE_FORCED);
  if (s->dof < 0) return 1;
  s->value = hze_real(b, P_VALUE);
  s->amp = hze_real(b, P_AMP);
  s->omega = 2.0 * M_PI * hze_real(b, P_FREQ);
  s->phase = hze_real(b, P_PHASE);
  /* on a rotation the generalized force is a torque: "force" (N*m) stays the name scripts use,
   * "torque" names it truly */
  s->torque = hze_dof_kind_of(b, s->dof) == HZE_ANGLE;
  hze_output(b, "force", s->torque ? "N*m" : "N");
  if (s->torque) hze_output(b, "torque", "N*m");
  return 0;
}

static double value(const force* s, double t) { return s->value + s->amp * sin(s->omega * t + s->phase); }

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const force* s = impl;
  f[s->dof] += value(s, ev->t);
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const force* s = impl;
  out[0] = value(s, ev->t);
  if (s->torque) out[1] = out[0];
}

const hze_type hze_force_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "force",
    .doc = "Prescribed force or torque on one DOF: constant plus an optional harmonic part.",
    .params = params,
    .nparam = NPARAM,
    .declare = declare,
    .destroy = free,
    .forces = forces,
    .outputs = outputs,
};
