/*
 * linear_coupling.c — see linear_coupling.h.  physics.md 1 (Ks, Cs, Kh, Ch, Kf1, Cf1, ...).
 */
#include <stdlib.h>

#include "linear_coupling.h"

static double side(const double* x, int i) { return i == HZE_GROUND ? 0.0 : x[i]; }

int hzc_linear_coupling_declare(hze_build* b, void** impl, hze_dof_kind kind, const char* force_name,
                               const char* force_unit, const char* defl_unit) {
  hzc_linear_coupling* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  s->a = hze_bind_dof(b, HZC_LC_A, NULL, HZE_FORCED);
  s->b = hze_bind_dof(b, HZC_LC_B, NULL, HZE_FORCED);
  s->k = hze_real(b, HZC_LC_K);
  s->c = hze_real(b, HZC_LC_C);
  *impl = s;
  if (s->a == -2 || s->b == -2) return 1;
  if (s->a == HZE_GROUND && s->b == HZE_GROUND) return hze_fail(b, HZC_LC_A, "both ends are ground");
  if (s->a == s->b) return hze_fail(b, HZC_LC_B, "is the same DOF as 'a'");
  const char* want = kind == HZE_ANGLE ? "a rotation (use spring for translations)"
                                       : "a translation (use shaft for rotations)";
  if (s->a >= 0 && hze_dof_kind_of(b, s->a) != kind) return hze_fail(b, HZC_LC_A, "must be %s", want);
  if (s->b >= 0 && hze_dof_kind_of(b, s->b) != kind) return hze_fail(b, HZC_LC_B, "must be %s", want);
  if (s->c < 0)
    hze_warn(b, HZC_LC_C, "negative damping %g feeds energy into the model (self-excitation)", s->c);
  hze_output(b, force_name, force_unit);
  hze_output(b, "deflection", defl_unit);
  return 0;
}

void hzc_linear_coupling_forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const hzc_linear_coupling* s = impl;
  double F = s->k * (side(ev->q, s->a) - side(ev->q, s->b)) +
             s->c * (side(ev->v, s->a) - side(ev->v, s->b));
  if (s->a >= 0) f[s->a] -= F;
  if (s->b >= 0) f[s->b] += F;
}

void hzc_linear_coupling_jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const hzc_linear_coupling* s = impl;
  int n = s->a >= 0 && s->b >= 0 ? 2 : 1; /* local DOFs bound */
  (void)ev;
  int idx[2] = {s->a, s->b};
  double sign[2] = {1.0, -1.0};
  for (int r = 0; r < 2; r++)
    for (int c = 0; c < 2; c++) {
      if (idx[r] < 0 || idx[c] < 0) continue;
      /* f_r = -sign_r * F, dF/dq_c = sign_c * k */
      jac->dfdq[idx[r] * n + idx[c]] -= sign[r] * sign[c] * s->k;
      jac->dfdv[idx[r] * n + idx[c]] -= sign[r] * sign[c] * s->c;
    }
}

void hzc_linear_coupling_outputs(const void* impl, const hze_eval* ev, double* out) {
  const hzc_linear_coupling* s = impl;
  double d = side(ev->q, s->a) - side(ev->q, s->b);
  out[0] = s->k * d + s->c * (side(ev->v, s->a) - side(ev->v, s->b));
  out[1] = d;
}

double hzc_linear_coupling_energy(const void* impl, const hze_eval* ev) {
  const hzc_linear_coupling* s = impl;
  double d = side(ev->q, s->a) - side(ev->q, s->b);
  return 0.5 * s->k * d * d;
}

void hzc_linear_coupling_destroy(void* impl) { free(impl); }
