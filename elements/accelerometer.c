/*
 * accelerometer.c — a piezoelectric accelerometer on a housing (physics.md 12.5): a seismic mass m
 * on a spring k = m wn^2 and a damper c = 2 zeta m wn, mounted on one translation DOF.  The
 * element creates the mass's DOF "<name>.x"; its output is what the sensor reports, the crystal's
 * strain scaled to acceleration,
 *     a_measured = -wn^2 z,   z = x_mass - x_housing,
 * which is the housing's acceleration below the resonance, a_h wn^2 / (wn^2 - w^2 + 2 i zeta wn w)
 * in general: the peak of 1/(2 zeta) at the mounted resonance, and the roll-off above it.  The
 * mass loads the housing (it is part of the model).  Declare it after the body it sits on.
 *
 * With `lowpass` > 0 the output passes the acquisition's anti-alias filter first: a 4th-order
 * Butterworth low-pass, two 2nd-order sections (damping ratios 0.9239 and 0.3827) integrated with
 * the model as two more DOFs "<name>.f1", "<name>.f2" of unit mass, holding the filtered signal
 * scaled by 1e-7 s^2 (so that they are of the size of a displacement for the tolerances).  Nothing
 * pushes back on the structure.
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_DOF, P_FREQ, P_ZETA, P_MASS, P_LOWPASS, NPARAM };

static const hze_param params[NPARAM] = {
    [P_DOF] = {"dof", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL,
               "the housing translation it is mounted on", NULL, 0},
    [P_FREQ] = {"resonance", HZE_REAL, "Hz", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
                "mounted resonance frequency", NULL, 0},
    [P_ZETA] = {"damping", HZE_REAL, "", 0.03, 0, 2, HZE_MIN_EXCLUSIVE, NULL, "damping ratio", NULL, 0},
    [P_MASS] = {"mass", HZE_REAL, "kg", 0.01, 0, HUGE_VAL, HZE_MIN_EXCLUSIVE, NULL,
                "seismic mass (with the mount, as it loads the housing)", NULL, 0},
    [P_LOWPASS] = {"lowpass", HZE_REAL, "Hz", 0, 0, HUGE_VAL, 0, NULL,
                   "corner of a 4th-order Butterworth anti-alias filter on the output (0: none)", NULL, 0},
};

#define FSCALE 1e-7 /* filter states hold the filtered acceleration times this, s^2 */
static const double ZF[2] = {0.92387953251128674, 0.38268343236508978}; /* cos(pi/8), cos(3pi/8) */

typedef struct accel {
  int h, s;   /* local: housing, seismic mass */
  int f1, f2; /* filter sections, -1 without */
  double k, c, w2;
  double wf; /* filter corner, rad/s */
} accel;

static int declare(hze_build* b, void** impl) {
  accel* a = calloc(1, sizeof *a);
  if (!a) return hze_fail(b, -1, "out of memory");
  *impl = a;
  double m = hze_real(b, P_MASS), wn = 2.0 * M_PI * hze_real(b, P_FREQ);
  a->h = hze_bind_dof(b, P_DOF, NULL, HZE_FORCED);
  if (a->h < 0) return 1;
  if (hze_dof_kind_of(b, a->h) != HZE_DISPLACEMENT)
    return hze_fail(b, P_DOF, "must be a translation");
  a->s = hze_new_dof(b, "x", HZE_DISPLACEMENT, m);
  if (a->s < 0) return 1;
  a->w2 = wn * wn;
  a->k = m * wn * wn;
  a->c = 2.0 * hze_real(b, P_ZETA) * m * wn;
  a->f1 = a->f2 = -1;
  a->wf = 2.0 * M_PI * hze_real(b, P_LOWPASS);
  if (a->wf > 0) {
    a->f1 = hze_new_dof(b, "f1", HZE_DISPLACEMENT, 1.0);
    a->f2 = hze_new_dof(b, "f2", HZE_DISPLACEMENT, 1.0);
    if (a->f1 < 0 || a->f2 < 0) return 1;
  }
  hze_output(b, "acceleration", "m/s^2");
  hze_output(b, "relative", "m");
  return 0;
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const accel* a = impl;
  double F = a->k * (ev->q[a->s] - ev->q[a->h]) + a->c * (ev->v[a->s] - ev->v[a->h]);
  f[a->s] -= F;
  f[a->h] += F;
  if (a->f1 >= 0) { /* u'' + 2 zeta wf u' + wf^2 u = wf^2 input, twice */
    double in = -a->w2 * (ev->q[a->s] - ev->q[a->h]) * FSCALE, w2f = a->wf * a->wf;
    f[a->f1] += w2f * (in - ev->q[a->f1]) - 2.0 * ZF[0] * a->wf * ev->v[a->f1];
    f[a->f2] += w2f * (ev->q[a->f1] - ev->q[a->f2]) - 2.0 * ZF[1] * a->wf * ev->v[a->f2];
  }
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  (void)ev;
  const accel* a = impl;
  int n = a->f1 >= 0 ? 4 : 2, s = a->s, h = a->h;
  jac->dfdq[s * n + s] -= a->k, jac->dfdq[s * n + h] += a->k;
  jac->dfdq[h * n + s] += a->k, jac->dfdq[h * n + h] -= a->k;
  jac->dfdv[s * n + s] -= a->c, jac->dfdv[s * n + h] += a->c;
  jac->dfdv[h * n + s] += a->c, jac->dfdv[h * n + h] -= a->c;
  if (a->f1 >= 0) {
    int f1 = a->f1, f2 = a->f2;
    double w2f = a->wf * a->wf, g = -a->w2 * FSCALE * w2f;
    jac->dfdq[f1 * n + s] += g, jac->dfdq[f1 * n + h] -= g;
    jac->dfdq[f1 * n + f1] -= w2f, jac->dfdv[f1 * n + f1] -= 2.0 * ZF[0] * a->wf;
    jac->dfdq[f2 * n + f1] += w2f, jac->dfdq[f2 * n + f2] -= w2f;
    jac->dfdv[f2 * n + f2] -= 2.0 * ZF[1] * a->wf;
  }
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const accel* a = impl;
  double z = ev->q[a->s] - ev->q[a->h];
  out[0] = a->f1 >= 0 ? ev->q[a->f2] / FSCALE : -a->w2 * z;
  out[1] = z;
}

static double energy(const void* impl, const hze_eval* ev) {
  const accel* a = impl;
  double z = ev->q[a->s] - ev->q[a->h];
  return 0.5 * a->k * z * z;
}

const hze_type hze_accelerometer_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "accelerometer",
    .doc =
        "Accelerometer: a seismic mass on a spring-damper (resonance, damping) mounted on a "
        "housing DOF; its output is the acceleration the sensor reports.",
    .params = params,
    .nparam = NPARAM,
    .flags = HZE_TYPE_CREATES_DOFS,
    .declare = declare,
    .destroy = free,
    .forces = forces,
    .jacobian = jacobian,
    .outputs = outputs,
    .energy = energy,
};
