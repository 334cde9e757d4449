/*
 * test_linear.c — linear limits against closed forms (physics.md 7):
 *   a mass on a spring-damper rings at sqrt(k/m) sqrt(1 - zeta^2) and decays at zeta omega_n;
 *   a 2-DOF translational chain and a 2-DOF torsional chain ring at their eigenfrequencies when
 *   started in a mode shape; an undamped multi-DOF model conserves energy; CVODE/KLU,
 *   CVODE/dense, IDA/KLU and IDA/dense agree; a prescribed-speed drive (IDA) supplies the load.
 */
#include "test_util.h"

static hz_options opts(const hz_model* m, double rtol) {
  hz_options o;
  hz_options_default(&o, m);
  o.rtol = rtol;
  return o;
}

static void test_sdof(void) {
  const double mass = 2.0, k = 8e4, zeta = 0.02;
  hz_model* m = hzt_model("tests/models/sdof.lua", NULL, 0);
  hz_options o = opts(m, 1e-9);
  hzt_series s = hzt_run(m, &o);
  int cx = hzt_channel(m, "x");
  double wn = sqrt(k / mass), wd = wn * sqrt(1 - zeta * zeta);
  CHECK_REL(2 * M_PI / hzt_period(&s, cx), wd, 1e-5, "sdof damped frequency (rad/s)");
  /* decay: least-squares slope of log(peak) against time, peaks refined by a parabola */
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int np = 0;
  for (long i = 1; i + 1 < s.n; i++) {
    double a = hzt_at(&s, i - 1, cx), b = hzt_at(&s, i, cx), c = hzt_at(&s, i + 1, cx);
    if (!(b > a && b >= c)) continue;
    double den = a - 2 * b + c, off = 0.5 * (a - c) / den;
    double peak = b - 0.25 * (a - c) * off, tp = s.t[i] + off * (s.t[1] - s.t[0]);
    sx += tp, sy += log(peak), sxx += tp * tp, sxy += tp * log(peak), np++;
  }
  double slope = (np * sxy - sx * sy) / (np * sxx - sx * sx);
  CHECK(np > 10, "expected more than 10 peaks, got %d", np);
  CHECK_REL(-slope, zeta * wn, 1e-4, "sdof decay rate zeta*wn (1/s)");
  /* the acceleration channel is the right-hand side: a = -(k x + c v)/m */
  int cv = hzt_channel(m, "v"), ca = hzt_channel(m, "a");
  double worst = 0;
  for (long i = 0; i < s.n; i++) {
    double want = -(k * hzt_at(&s, i, cx) + 2 * zeta * sqrt(k * mass) * hzt_at(&s, i, cv)) / mass;
    worst = fmax(worst, fabs(hzt_at(&s, i, ca) - want));
  }
  CHECK(worst < 1e-9, "acceleration channel differs from -(kx+cv)/m by %g m/s^2", worst);
  hzt_series_free(&s);
  hz_model_free(m);
}

/* omega^2 of det(K - w^2 M) = 0 for the chain ground -k1- m1 -k2- m2 */
static void chain_modes(double m1, double m2, double k1, double k2, double w2[2], double ratio[2]) {
  double a = m1 * m2, b = -(m1 * k2 + m2 * (k1 + k2)), c = k1 * k2;
  double disc = sqrt(b * b - 4 * a * c);
  w2[0] = (-b - disc) / (2 * a);
  w2[1] = (-b + disc) / (2 * a);
  for (int i = 0; i < 2; i++) ratio[i] = (k1 + k2 - w2[i] * m1) / k2; /* x2 / x1 */
}

static void test_chain(const char* file, const char* n1, const char* n2, double m1, double m2,
                       double k1, double k2, double amp, const char* what) {
  double w2[2], ratio[2];
  chain_modes(m1, m2, k1, k2, w2, ratio);
  for (int mode = 0; mode < 2; mode++) {
    char v1[64], v2[64], label[96];
    snprintf(v1, sizeof v1, "%.17g", amp);
    snprintf(v2, sizeof v2, "%.17g", amp * ratio[mode]);
    hz_override sets[2] = {{n1, v1}, {n2, v2}};
    hz_model* m = hzt_model(file, sets, 2);
    hz_options o = opts(m, 1e-9);
    hzt_series s = hzt_run(m, &o);
    snprintf(label, sizeof label, "%s mode %d frequency (rad/s)", what, mode + 1);
    CHECK_REL(2 * M_PI / hzt_period(&s, 0), sqrt(w2[mode]), 1e-5, label);
    /* started in a mode shape, the two DOFs stay in proportion */
    double worst = 0;
    for (long i = 0; i < s.n; i++)
      worst = fmax(worst, fabs(hzt_at(&s, i, 1) - ratio[mode] * hzt_at(&s, i, 0)));
    CHECK(worst < 1e-5 * amp, "%s mode %d: shape drifts by %g", what, mode + 1, worst);
    hzt_series_free(&s);
    hz_model_free(m);
  }
}

static void test_energy(void) {
  hz_model* m = hzt_model("tests/models/undamped3.lua", NULL, 0);
  hz_options o = opts(m, 1e-10);
  hzt_series s = hzt_run(m, &o);
  double e0 = hzt_at(&s, 0, 0), worst = 0;
  for (long i = 0; i < s.n; i++) worst = fmax(worst, fabs(hzt_at(&s, i, 0) - e0));
  CHECK(e0 > 0, "initial energy %g", e0);
  CHECK(worst < 1e-6 * e0, "undamped energy drifts by %.3g of %.6g J over 2 s", worst / e0, e0);
  printf("  --  undamped energy drift over 2 s (~40 periods)       %.3g (relative)\n", worst / e0);
  hzt_series_free(&s);
  hz_model_free(m);
}

static void test_solver_agreement(void) {
  hz_model* m = hzt_model("tests/models/chain2.lua", NULL, 0);
  hz_solver sv[4] = {HZ_CVODE, HZ_CVODE, HZ_IDA, HZ_IDA};
  hz_linsol ls[4] = {HZ_KLU, HZ_DENSE, HZ_KLU, HZ_DENSE};
  const char* names[4] = {"cvode/klu", "cvode/dense", "ida/klu", "ida/dense"};
  hzt_series s[4];
  for (int i = 0; i < 4; i++) {
    hz_options o = opts(m, 1e-9);
    o.solver = sv[i];
    o.linsol = ls[i];
    s[i] = hzt_run(m, &o);
  }
  for (int i = 1; i < 4; i++) {
    double worst = 0;
    CHECK(s[i].n == s[0].n, "%s: %ld samples vs %ld", names[i], s[i].n, s[0].n);
    for (long k = 0; k < s[0].n && k < s[i].n; k++)
      for (int c = 0; c < 2; c++) worst = fmax(worst, fabs(hzt_at(&s[i], k, c) - hzt_at(&s[0], k, c)));
    CHECK(worst < 1e-8, "%s differs from cvode/klu by %g m (amplitude 1e-3 m)", names[i], worst);
    printf("  --  %-12s vs cvode/klu: max difference %.3g m\n", names[i], worst);
  }
  /* KLU and dense solve the same Newton systems: same steps */
  for (int i = 0; i < 4; i++) hzt_series_free(&s[i]);
  hz_model_free(m);
}

static void test_prescribed_speed(void) {
  hz_model* m = hzt_model("tests/models/drive_ida.lua", NULL, 0);
  CHECK(m->ncon == 1, "drive_ida has %d constraints", m->ncon);
  hz_options o = opts(m, 1e-8);
  o.solver = HZ_IDA;
  hzt_series s = hzt_run(m, &o);
  long last = s.n - 1;
  CHECK_REL(hzt_at(&s, last, 0), 5.0, 1e-4, "drive torque = brake torque (N*m)");
  CHECK_REL(hzt_at(&s, last, 1), 5.0 / 2e3, 1e-4, "coupling twist = T/k (rad)");
  CHECK_REL(hzt_at(&s, last, 2), 600 * 2 * M_PI / 60, 1e-6, "rotor speed (rad/s)");
  hzt_series_free(&s);
  /* CVODE cannot take the constraint: a clear error, not a crash */
  hz_options oc = opts(m, 1e-6);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  int rc = hz_run(m, d, &oc, NULL, NULL, &err);
  CHECK(rc == HZ_ERR_INPUT && strstr(err.msg, "use solver ida") && strstr(err.msg, "'drive'"),
        "cvode on a constrained model: rc %d, '%s'", rc, err.msg);
  hz_data_free(d);
  hz_model_free(m);
}

int main(void) {
  test_sdof();
  test_chain("tests/models/chain2.lua", "x1", "x2", 1.0, 0.5, 2e4, 1e4, 1e-3, "2-DOF chain");
  test_chain("tests/models/torsion2.lua", "th1", "th2", 2e-3, 5e-3, 1e3, 4e3, 1e-2, "torsional chain");
  test_energy();
  test_solver_agreement();
  test_prescribed_speed();
  return hzt_finish();
}
