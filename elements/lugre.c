/*
 * lugre.c — LuGre dynamic friction between two DOFs (or a DOF and ground), Canudas de Wit,
 * Olsson, Åström & Lischinsky 1995.  The element owns one state, the mean bristle deflection z:
 *     z' = w - sigma0 |w| z / g(w),   g(w) = Fc + (Fs - Fc) exp(-(w/vs)^2),   w = v_a - v_b,
 *     F  = sigma0 z + sigma1 z' + sigma2 w,   -F on a, +F on b.
 * It sticks with a stiffness sigma0 below the breakaway force Fs, slides with the Stribeck
 * curve g(w) + sigma2 w, and has no switching: the friction force is a smooth function of the
 * state except for |w| at w = 0.  physics.md 11.
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"

enum { P_A, P_B, P_FC, P_FS, P_VS, P_S0, P_S1, P_S2, NPARAM };

static const hze_param params[NPARAM] = {
    [P_A] = {"a", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL,
             "first DOF (the friction acts against its motion relative to b)", NULL, 0},
    [P_B] = {"b", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
             "second DOF, or \"ground\" (default)", NULL, 0},
    [P_FC] = {"Fc", HZE_REAL, "N or N*m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
              "Coulomb (sliding) friction force", NULL, 0},
    [P_FS] = {"Fs", HZE_REAL, "N or N*m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
              "breakaway (static) friction force, >= Fc", NULL, 0},
    [P_VS] = {"vs", HZE_REAL, "m/s or rad/s", 0.01, 0, HUGE_VAL, HZE_MIN_EXCLUSIVE, NULL,
              "Stribeck velocity", NULL, 0},
    [P_S0] = {"sigma0", HZE_REAL, "N/m or N*m/rad", 0, 0, HUGE_VAL,
              HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL, "bristle stiffness", NULL, 0},
    [P_S1] = {"sigma1", HZE_REAL, "N*s/m or N*m*s/rad", 0, 0, HUGE_VAL, 0, NULL, "bristle damping", NULL, 0},
    [P_S2] = {"sigma2", HZE_REAL, "N*s/m or N*m*s/rad", 0, 0, HUGE_VAL, 0, NULL,
              "viscous friction", NULL, 0},
};

typedef struct lugre {
  int a, b; /* local DOF index, or HZE_GROUND */
  double fc, dfs, vs, s0, s1, s2;
  int torque; /* between rotations: the friction force also as output "torque" */
} lugre;

static int check(hze_build* b) {
  if (hze_real(b, P_FS) < hze_real(b, P_FC))
    return hze_fail(b, P_FS, "breakaway force %g is below the Coulomb force Fc = %g",
                    hze_real(b, P_FS), hze_real(b, P_FC));
  return 0;
}

static int declare(hze_build* b, void** impl) {
  int a = hze_bind_dof(b, P_A, NULL, HZE_FORCED);
  int g = hze_bind_dof(b, P_B, NULL, HZE_FORCED);
  if (a == HZE_FAILED || g == HZE_FAILED) return 1;
  if (a == HZE_GROUND) return hze_fail(b, P_A, "needs a DOF, not ground");
  if (g != HZE_GROUND && hze_dof_kind_of(b, a) != hze_dof_kind_of(b, g))
    return hze_fail(b, P_B, "connects a translation and a rotation");
  lugre* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->a = a, s->b = g;
  s->fc = hze_real(b, P_FC);
  s->dfs = hze_real(b, P_FS) - s->fc;
  s->vs = hze_real(b, P_VS);
  s->s0 = hze_real(b, P_S0), s->s1 = hze_real(b, P_S1), s->s2 = hze_real(b, P_S2);
  int ang = hze_dof_kind_of(b, a) == HZE_ANGLE;
  /* bristle deflections are of order Fs / sigma0: resolve a thousandth of that */
  int z = hze_new_state(b, "z", ang ? "rad" : "m", 0.0, 1e-3 * hze_real(b, P_FS) / s->s0);
  if (z == HZE_FAILED) return 1;
  hze_state_reads(b, z, a), hze_state_drives(b, z, a);
  if (g != HZE_GROUND) hze_state_reads(b, z, g), hze_state_drives(b, z, g);
  hze_output(b, "force", ang ? "N*m" : "N");
  hze_output(b, "z", ang ? "rad" : "m");
  s->torque = ang; /* "force" stays the name scripts use, "torque" names it truly */
  if (ang) hze_output(b, "torque", "N*m");
  return 0;
}

static double rel_velocity(const lugre* s, const hze_eval* ev) {
  return ev->v[s->a] - (s->b >= 0 ? ev->v[s->b] : 0.0);
}

/* z', F and their derivatives with respect to w and z */
typedef struct lugre_eval {
  double zd, f, dzd_dw, dzd_dz, df_dw, df_dz;
} lugre_eval;

static lugre_eval eval(const lugre* s, double w, double z) {
  lugre_eval e;
  double x = w / s->vs, ex = exp(-x * x);
  double g = s->fc + s->dfs * ex, dg = s->dfs * ex * (-2 * x / s->vs);
  double aw = fabs(w), sg = (w > 0) - (w < 0);
  e.zd = w - s->s0 * aw * z / g;
  e.dzd_dz = -s->s0 * aw / g;
  e.dzd_dw = 1 - s->s0 * z * (sg * g - aw * dg) / (g * g);
  e.f = s->s0 * z + s->s1 * e.zd + s->s2 * w;
  e.df_dz = s->s0 + s->s1 * e.dzd_dz;
  e.df_dw = s->s1 * e.dzd_dw + s->s2;
  return e;
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const lugre* s = impl;
  lugre_eval e = eval(s, rel_velocity(s, ev), ev->z[0]);
  f[s->a] -= e.f;
  if (s->b >= 0) f[s->b] += e.f;
}

static void rates(const void* impl, const hze_eval* ev, double* zdot) {
  const lugre* s = impl;
  zdot[0] = eval(s, rel_velocity(s, ev), ev->z[0]).zd;
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const lugre* s = impl;
  lugre_eval e = eval(s, rel_velocity(s, ev), ev->z[0]);
  int n = s->b >= 0 ? 2 : 1; /* bound DOFs: a (and b) */
  jac->dfdv[s->a * n + s->a] -= e.df_dw;
  jac->dfdz[s->a] -= e.df_dz; /* one state: row a of dfdz is entry a */
  jac->dzdv[s->a] += e.dzd_dw;
  if (s->b >= 0) {
    jac->dfdv[s->a * n + s->b] += e.df_dw;
    jac->dfdv[s->b * n + s->a] += e.df_dw;
    jac->dfdv[s->b * n + s->b] -= e.df_dw;
    jac->dfdz[s->b] += e.df_dz;
    jac->dzdv[s->b] -= e.dzd_dw;
  }
  jac->dzdz[0] += e.dzd_dz;
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const lugre* s = impl;
  out[0] = eval(s, rel_velocity(s, ev), ev->z[0]).f;
  out[1] = ev->z[0];
  if (s->torque) out[2] = out[0];
}

/* the bristles' stored energy, 1/2 sigma0 z^2 */
static double energy(const void* impl, const hze_eval* ev) {
  const lugre* s = impl;
  return 0.5 * s->s0 * ev->z[0] * ev->z[0];
}

const hze_type hze_lugre_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "lugre",
    .doc =
        "LuGre dynamic friction between two DOFs or a DOF and ground: a bristle-deflection "
        "state z, stick with stiffness sigma0 below Fs, the Stribeck curve when sliding.",
    .params = params,
    .nparam = NPARAM,
    .check = check,
    .declare = declare,
    .destroy = free,
    .forces = forces,
    .jacobian = jacobian,
    .outputs = outputs,
    .energy = energy,
    .rates = rates,
};
