/*
 * cubic_spring.c — an out-of-tree hertz element: a hardening (or softening) spring-damper,
 *     F = k1 d + k3 d^3 + c d',   d = q_a - q_b,
 * acting -F on a and +F on b (b may be ground).  A single mass on it is the Duffing oscillator:
 * undamped, at amplitude A its angular frequency is
 *     w = (pi / 2K(m)) * w0 * sqrt(1 + k3 A^2 / k1),   m = k3 A^2 / (2 (k1 + k3 A^2)),
 * w0 = sqrt(k1 / mass), K the complete elliptic integral of the first kind — it stiffens with
 * amplitude.  Its potential energy is k1 d^2 / 2 + k3 d^4 / 4.
 *
 * Build against an installed hertz and load it from a model with `plugin "libcubic_spring.so"`:
 *     cc -O2 -shared -fPIC $(pkg-config --cflags hertz) cubic_spring.c -o libcubic_spring.so
 * See docs/elements.md.
 */
#include <math.h>
#include <stdlib.h>

#include <hertz_element.h>

enum { P_A, P_B, P_K1, P_K3, P_C, NPARAM };

static const hze_param params[NPARAM] = {
    [P_A] = {"a", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "first DOF (a translation)", NULL, 0},
    [P_B] = {"b", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL, "second DOF, or ground (default)", NULL, 0},
    [P_K1] = {"k1", HZE_REAL, "N/m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL, "linear stiffness", NULL, 0},
    [P_K3] = {"k3", HZE_REAL, "N/m^3", 0, -HUGE_VAL, HUGE_VAL, 0, NULL, "cubic stiffness (> 0 hardening)", NULL, 0},
    [P_C] = {"c", HZE_REAL, "N*s/m", 0, 0, HUGE_VAL, 0, NULL, "viscous damping", NULL, 0},
};

typedef struct cubic {
  int a, b; /* local DOFs; b may be HZE_GROUND */
  int n;    /* bound DOFs: 1 or 2 */
  double k1, k3, c;
} cubic;

static int declare(hze_build* b, void** impl) {
  cubic* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->a = hze_bind_dof(b, P_A, NULL, HZE_FORCED);
  s->b = hze_bind_dof(b, P_B, NULL, HZE_FORCED);
  if (s->a < 0 || s->b == -2) return 1;
  if (s->a == s->b) return hze_fail(b, P_B, "is the same DOF as 'a'");
  if (hze_dof_kind_of(b, s->a) != HZE_DISPLACEMENT) return hze_fail(b, P_A, "must be a translation");
  s->n = s->b >= 0 ? 2 : 1;
  s->k1 = hze_real(b, P_K1);
  s->k3 = hze_real(b, P_K3);
  s->c = hze_real(b, P_C);
  hze_output(b, "force", "N");
  hze_output(b, "deflection", "m");
  return 0;
}

static double defl(const cubic* s, const double* x) { return x[s->a] - (s->b >= 0 ? x[s->b] : 0.0); }

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const cubic* s = impl;
  double d = defl(s, ev->q), F = s->k1 * d + s->k3 * d * d * d + s->c * defl(s, ev->v);
  f[s->a] -= F;
  if (s->b >= 0) f[s->b] += F;
}

/* dF/dd = k1 + 3 k3 d^2, dF/dd' = c; f_a = -F, f_b = +F, d = q_a - q_b */
static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const cubic* s = impl;
  double d = defl(s, ev->q), kt = s->k1 + 3 * s->k3 * d * d;
  int idx[2] = {s->a, s->b};
  double sign[2] = {1, -1};
  for (int r = 0; r < 2; r++)
    for (int c = 0; c < 2; c++) {
      if (idx[r] < 0 || idx[c] < 0) continue;
      jac->dfdq[idx[r] * s->n + idx[c]] -= sign[r] * sign[c] * kt;
      jac->dfdv[idx[r] * s->n + idx[c]] -= sign[r] * sign[c] * s->c;
    }
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const cubic* s = impl;
  double d = defl(s, ev->q);
  out[0] = s->k1 * d + s->k3 * d * d * d + s->c * defl(s, ev->v);
  out[1] = d;
}

static double energy(const void* impl, const hze_eval* ev) {
  const cubic* s = impl;
  double d = defl(s, ev->q);
  return 0.5 * s->k1 * d * d + 0.25 * s->k3 * d * d * d * d;
}

static const hze_type cubic_spring_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "cubic_spring",
    .doc = "Spring-damper with a cubic stiffness term: F = k1 d + k3 d^3 + c d'.",
    .params = params,
    .nparam = NPARAM,
    .declare = declare,
    .destroy = free,
    .forces = forces,
    .jacobian = jacobian,
    .outputs = outputs,
    .energy = energy,
};

static const hze_type* const types[] = {&cubic_spring_type};
HZE_PLUGIN(types);
