/*
 * lowpass.c — a first-order low-pass sensor filter on one DOF: the element owns one state y,
 *     tau y' = gain u - y,    u = q or v of the input DOF,
 * the transfer function gain / (1 + tau s), cut-off 1 / (2 pi tau).  It only reads the DOF (no
 * force), so it models a transducer's or an anti-aliasing filter's lag on a channel without
 * touching the mechanics.  physics.md 9.
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_INPUT, P_QUANTITY, P_TAU, P_GAIN, P_Y0, NPARAM };

static const hze_param params[NPARAM] = {
    [P_INPUT] = {"input", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "the DOF the sensor reads", NULL, 0},
    [P_QUANTITY] = {"quantity", HZE_ENUM, "", 0, 0, 0, 0, "displacement|velocity",
                    "what of the DOF is filtered: its displacement q or its velocity v", NULL, 0},
    [P_TAU] = {"tau", HZE_REAL, "s", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
               "time constant (cut-off frequency 1/(2 pi tau))", NULL, 0},
    [P_GAIN] = {"gain", HZE_REAL, "", 1, -HUGE_VAL, HUGE_VAL, 0, NULL,
                "static gain (output units per input unit)", NULL, 0},
    [P_Y0] = {"y0", HZE_REAL, "", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
              "initial output, in the output's unit", NULL, 0},
};

typedef struct lowpass {
  int u;        /* local index of the input DOF */
  int velocity; /* 1: u = v, 0: u = q */
  double rate;  /* 1 / tau */
  double gain;
  double tau;
} lowpass;

static int declare(hze_build* b, void** impl) {
  int u = hze_bind_dof(b, P_INPUT, NULL, HZE_READ);
  if (u == HZE_FAILED) return 1;
  if (u == HZE_GROUND) return hze_fail(b, P_INPUT, "needs a DOF, not ground");
  lowpass* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->u = u;
  s->velocity = hze_enum(b, P_QUANTITY) == 1;
  s->tau = hze_real(b, P_TAU);
  s->rate = 1.0 / s->tau;
  s->gain = hze_real(b, P_GAIN);
  int ang = hze_dof_kind_of(b, u) == HZE_ANGLE;
  static const char* units[2][2] = {{"m", "m/s"}, {"rad", "rad/s"}};
  /* the smallest output that matters: the input's, through the gain */
  double scale = hze_atol_scale(hze_dof_kind_of(b, u), s->velocity) *
                 (s->gain != 0 ? fabs(s->gain) : 1.0);
  const char* unit = s->gain == 1.0 ? units[ang][s->velocity] : "";
  int y = hze_new_state(b, "y", unit, hze_real(b, P_Y0), scale);
  if (y == HZE_FAILED) return 1;
  hze_state_reads(b, y, u);
  hze_output(b, "y", unit);
  return 0;
}

static void rates(const void* impl, const hze_eval* ev, double* zdot) {
  const lowpass* s = impl;
  double u = s->velocity ? ev->v[s->u] : ev->q[s->u];
  zdot[0] = (s->gain * u - ev->z[0]) * s->rate;
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  (void)ev;
  const lowpass* s = impl;
  (s->velocity ? jac->dzdv : jac->dzdq)[s->u] = s->gain * s->rate; /* state 0's row */
  jac->dzdz[0] = -s->rate;
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  (void)impl;
  out[0] = ev->z[0];
}

static void metadata(const void* impl, const hze_eval* ev, hze_meta* m) {
  (void)ev;
  const lowpass* s = impl;
  hze_meta_real(m, "cutoff_frequency", 1.0 / (2 * M_PI * s->tau), "Hz");
}

const hze_type hze_lowpass_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "lowpass",
    .doc =
        "First-order low-pass sensor filter on a DOF's displacement or velocity: an element "
        "state y with tau y' = gain u - y; output y.",
    .params = params,
    .nparam = NPARAM,
    .declare = declare,
    .destroy = free,
    .jacobian = jacobian,
    .outputs = outputs,
    .metadata = metadata,
    .rates = rates,
};
