/*
 * test_modes.c — the operating point and the linearisation against closed forms and against the
 * transient solver: eigenvalues of a 2-DOF chain and a torsional chain (fixed-free and free-free
 * with a rigid rotation) to 1e-8, damping ratios, degenerate pairs, the static gearbox (mesh
 * force = T/Rb, bearing loads = support loads to 1e-6), the errors where no equilibrium exists,
 * the 24-DOF gearbox's modes as peaks of a simulated impulse response, and the FRF against the
 * Fourier transform of a simulated impulse response.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hertz.h"
#include "hertz_analysis.h"
#include "hertz_linear.h"
#include "test_util.h"

static hz_modes_result modes_of(hz_model* m, hz_modes_options* mo) {
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  hz_modes_result r;
  int rc = hz_modes(m, d, NULL, mo, &r, &err);
  CHECK(rc == 0, "modes of %s: %s", m->name, err.msg);
  hz_data_free(d);
  return r;
}

/* two masses: m1 m2 lambda^2 - (m1 k2 + m2 (k1 + k2)) lambda + k1 k2 = 0 */
static void test_two_dof(void) {
  hz_model* m = hzt_model("tests/models/chain2.lua", NULL, 0);
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  hz_modes_result r = modes_of(m, &mo);
  double m1 = 1.0, m2 = 0.5, k1 = 2e4, k2 = 1e4;
  double b = m1 * k2 + m2 * (k1 + k2), a = m1 * m2, c = k1 * k2;
  double l1 = (b - sqrt(b * b - 4 * a * c)) / (2 * a), l2 = (b + sqrt(b * b - 4 * a * c)) / (2 * a);
  CHECK(r.nmode == 2 && r.method == HZ_MODES_SYMMETRIC, "chain2: %d modes, method %d", r.nmode,
        r.method);
  if (r.nmode == 2) {
    CHECK_REL(r.freq_hz[0], sqrt(l1) / (2 * M_PI), 1e-8, "chain2 mode 1 (Hz), closed form");
    CHECK_REL(r.freq_hz[1], sqrt(l2) / (2 * M_PI), 1e-8, "chain2 mode 2 (Hz), closed form");
    /* the first mode: x2 / x1 = k2 / (k2 - l1 m2), normalised with its largest entry +1 */
    double ratio = k2 / (k2 - l1 * m2);
    CHECK_REL(r.shape[0] / r.shape[1], 1 / ratio, 1e-8, "chain2 mode 1 shape x1/x2");
    /* strain energy shares of mode 1: k1 x1^2 / (k1 x1^2 + k2 (x2 - x1)^2) */
    double e1 = k1, e2 = k2 * (ratio - 1) * (ratio - 1);
    CHECK_REL(r.strain[0 * m->nelem + 2], e1 / (e1 + e2), 1e-8, "chain2 mode 1 strain share of k1");
  }
  hz_modes_free(&r);
  hz_model_free(m);
}

static void test_torsion_chain(void) {
  const int n = 6;
  double J = 1e-3, k = 1e4, w0 = 2 * sqrt(k / J);
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  hz_model* m = hzt_model("tests/models/torsion_chain.lua", NULL, 0);
  hz_modes_result r = modes_of(m, &mo);
  CHECK(r.nmode == n && r.nrigid == 0, "fixed-free chain: %d modes, %d rigid", r.nmode, r.nrigid);
  double worst = 0;
  for (int i = 0; i < r.nmode; i++)
    worst = fmax(
        worst,
        fabs(r.freq_hz[i] / (w0 * sin((2 * i + 1) * M_PI / (2 * (2 * n + 1))) / (2 * M_PI)) - 1));
  CHECK(worst < 1e-8, "fixed-free chain: frequencies off the closed form by %.3g", worst);
  printf(
      "  ok  fixed-free torsional chain, %d modes within %.2g of 2 sqrt(k/J) "
      "sin((2r-1)pi/(4N+2))\n",
      n, worst);
  hz_modes_free(&r);
  hz_model_free(m);
  /* free-free at 600 rpm, driven and braked: one rigid rotation, excluded */
  hz_override ff[3] = {{"grounded", "false"}, {"speed_rpm", "600"}, {"torque", "5"}};
  m = hzt_model("tests/models/torsion_chain.lua", ff, 3);
  r = modes_of(m, &mo);
  CHECK(r.nmode == n - 1 && r.nrigid == 1, "free-free chain: %d modes, %d rigid (want %d, 1)",
        r.nmode, r.nrigid, n - 1);
  worst = 0;
  for (int i = 0; i < r.nmode; i++)
    worst = fmax(worst, fabs(r.freq_hz[i] / (w0 * sin((i + 1) * M_PI / (2 * n)) / (2 * M_PI)) - 1));
  CHECK(worst < 1e-8, "free-free chain: frequencies off the closed form by %.3g", worst);
  printf(
      "  ok  free-free torsional chain at 600 rpm, rigid rotation excluded, %d modes within %.2g\n",
      r.nmode, worst);
  /* the static twist: shaft i carries the torque 5 N*m, so r_i - r_1 = -5 (i - 1) / k */
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  hz_static_options so;
  hz_static_options_default(&so);
  hz_static_report rep;
  CHECK(hz_static_solve(m, d, &so, y, &rep, &err) == 0, "free-free static: %s", err.msg);
  CHECK(rep.ref_dof >= 0 && strcmp(m->dof_name[rep.ref_dof], "r1.theta") == 0, "reference %d",
        rep.ref_dof);
  CHECK_REL(y[n - 1] - y[0], -5.0 * (n - 1) / k, 1e-8,
            "free-free chain: twist over the chain (rad)");
  free(y);
  hz_data_free(d);
  hz_modes_free(&r);
  hz_model_free(m);
}

static void test_damping(void) {
  /* SDOF: zeta = c / (2 sqrt(k m)), w_n = sqrt(k / m) */
  hz_override s[1] = {{"zeta", "0.15"}};
  hz_model* m = hzt_model("tests/models/sdof.lua", s, 1);
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  hz_modes_result r = modes_of(m, &mo);
  CHECK(r.nmode == 1 && r.method == HZ_MODES_STATE_SPACE, "sdof: %d modes, method %d", r.nmode,
        r.method);
  if (r.nmode == 1) {
    CHECK_REL(r.damping[0], 0.15, 1e-8, "sdof damping ratio");
    CHECK_REL(r.freq_hz[0], sqrt(8e4 / 2.0) / (2 * M_PI), 1e-8, "sdof natural frequency (Hz)");
    CHECK_REL(r.damped_hz[0], sqrt(8e4 / 2.0) * sqrt(1 - 0.15 * 0.15) / (2 * M_PI), 1e-8,
              "sdof damped frequency (Hz)");
  }
  hz_modes_free(&r);
  hz_model_free(m);
  /* stiffness-proportional damping, two masses: zeta_r = w_r c / (2 k) */
  hz_override t[1] = {{"c", "20"}};
  m = hzt_model("models/examples/two_mass.lua", t, 1);
  r = modes_of(m, &mo);
  for (int i = 0; i < r.nmode; i++) {
    double w = 2 * M_PI * r.freq_hz[i];
    CHECK_REL(r.damping[i], w * 20 / (2 * 1e4), 1e-8,
              i ? "two_mass mode 2 damping ratio" : "two_mass mode 1 damping ratio");
  }
  hz_modes_free(&r);
  hz_model_free(m);
}

static void test_degenerate(void) {
  hz_model* m = hzt_model("tests/models/iso_pair.lua", NULL, 0);
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  hz_modes_result r = modes_of(m, &mo);
  CHECK(r.nmode == 4, "iso_pair: %d modes", r.nmode);
  if (r.nmode == 4) {
    CHECK(r.multiplicity[0] == 2 && r.multiplicity[1] == 2 && r.set[0] == 0 && r.set[1] == 0 &&
              r.multiplicity[2] == 2 && r.set[2] == 2 && r.set[3] == 2,
          "iso_pair: multiplicities %d %d %d %d, sets %d %d %d %d", r.multiplicity[0],
          r.multiplicity[1], r.multiplicity[2], r.multiplicity[3], r.set[0], r.set[1], r.set[2],
          r.set[3]);
    double b = 1.0 * 1e4 + 0.5 * 3e4, a = 0.5, c = 2e8;
    CHECK_REL(r.freq_hz[1], sqrt((b - sqrt(b * b - 4 * a * c)) / (2 * a)) / (2 * M_PI), 1e-8,
              "iso_pair: the lower pair (Hz)");
    printf("  ok  iso_pair: two degenerate pairs found as pairs (%.4f, %.4f Hz)\n", r.freq_hz[0],
           r.freq_hz[2]);
  }
  hz_modes_free(&r);
  /* --count cutting a pair keeps its true multiplicity */
  mo.count = 1;
  r = modes_of(m, &mo);
  CHECK(r.nmode == 1 && r.multiplicity[0] == 2, "count 1: %d modes, multiplicity %d", r.nmode,
        r.multiplicity[0]);
  hz_modes_free(&r);
  hz_model_free(m);
}

/* a drive held at a prescribed speed: its angle is the reference, its multiplier the torque */
static void test_prescribed_speed(void) {
  hz_model* m = hzt_model("tests/models/drive_ida.lua", NULL, 0);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  double* out = calloc((size_t)m->nout, sizeof *out);
  hz_static_options so;
  hz_static_options_default(&so);
  hz_static_report rep;
  CHECK(hz_static_solve(m, d, &so, y, &rep, &err) == 0, "drive_ida static: %s", err.msg);
  CHECK_REL(y[1] - y[0], -5.0 / 2e3, 1e-8, "prescribed drive: shaft twist = -T/k (rad)");
  CHECK_REL(y[2 * m->ndof], 5.0, 1e-8, "prescribed drive: multiplier = the brake torque (N*m)");
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  hz_modes_result r;
  CHECK(hz_modes(m, d, y, &mo, &r, &err) == 0, "drive_ida modes: %s", err.msg);
  /* the motor held: the rotor on the coupling, sqrt(k/J) with zeta = c / (2 sqrt(k J)) */
  CHECK(r.nmode == 1 && r.nheld == 1, "drive_ida: %d modes, %d held", r.nmode, r.nheld);
  if (r.nmode == 1) {
    CHECK_REL(r.freq_hz[0], sqrt(2e3 / 4e-3) / (2 * M_PI), 1e-8,
              "prescribed drive: rotor mode (Hz)");
    CHECK_REL(r.damping[0], 0.5 / (2 * sqrt(2e3 * 4e-3)), 1e-8,
              "prescribed drive: rotor damping ratio");
  }
  hz_modes_free(&r);
  free(y), free(out);
  hz_data_free(d);
  hz_model_free(m);
}

static double out_of(const hz_model* m, const double* out, const char* elem, const char* name) {
  for (int e = 0; e < m->nelem; e++)
    if (strcmp(m->elem_name[e], elem) == 0)
      for (int k = 0; k < m->elem_outnum[e]; k++)
        if (strcmp(m->out_name[m->elem_outadr[e] + k], name) == 0)
          return out[m->elem_outadr[e] + k];
  fprintf(stderr, "FAIL: no output %s.%s\n", elem, name);
  exit(1);
}

static void test_static_gearbox(void) {
  const char* loads[2] = {"20", "70"};
  for (int c = 0; c < 2; c++) {
    hz_override s[1] = {{"load_Nm", loads[c]}};
    hz_model* m = hzt_model("models/gearbox_24dof.lua", s, 1);
    hz_error err = {0};
    hz_data* d = hz_data_new(m, &err);
    double* y = calloc((size_t)m->nstate, sizeof *y);
    double* out = calloc((size_t)m->nout, sizeof *out);
    hz_static_options so;
    hz_static_options_default(&so);
    hz_static_report rep;
    CHECK(hz_static_solve(m, d, &so, y, &rep, &err) == 0, "gearbox static: %s", err.msg);
    CHECK(hz_point_outputs(m, d, &so.point, y, out, &err) == 0, "outputs: %s", err.msg);
    double T2 = atof(loads[c]), a0 = 20 * M_PI / 180, rbg = 0.5 * 1.5e-3 * 84 * cos(a0);
    double rbp = 0.5 * 1.5e-3 * 23 * cos(a0);
    double fm = out_of(m, out, "mesh", "force");
    char what[128];
    snprintf(what, sizeof what, "%s N*m: mean mesh force = T2/Rbg (N)", loads[c]);
    CHECK_REL(fm, T2 / rbg, 1e-6, what);
    snprintf(what, sizeof what, "%s N*m: mean mesh force = T1/Rbp (N)", loads[c]);
    CHECK_REL(fm, T2 * rbp / rbg / rbp, 1e-6, what);
    /* the pinion's bearings carry the mesh force on the pinion: -Fm (sin a0, cos a0) */
    double fx = out_of(m, out, "bearing1", "fx") + out_of(m, out, "bearing2", "fx");
    double fy = out_of(m, out, "bearing1", "fy") + out_of(m, out, "bearing2", "fy");
    double gx = out_of(m, out, "bearing3", "fx") + out_of(m, out, "bearing4", "fx");
    double gy = out_of(m, out, "bearing3", "fy") + out_of(m, out, "bearing4", "fy");
    snprintf(what, sizeof what, "%s N*m: pinion bearings' loads = support load, y (N)", loads[c]);
    CHECK_REL(fy, -fm * cos(a0), 1e-6, what);
    snprintf(what, sizeof what, "%s N*m: pinion bearings' loads = support load, x (N)", loads[c]);
    CHECK_REL(fx, -fm * sin(a0), 1e-6, what);
    snprintf(what, sizeof what, "%s N*m: gear bearings' loads = support load, y (N)", loads[c]);
    CHECK_REL(gy, fm * cos(a0), 1e-6, what);
    snprintf(what, sizeof what, "%s N*m: gear bearings' loads = support load, x (N)", loads[c]);
    CHECK_REL(gx, fm * sin(a0), 1e-6, what);
    snprintf(what, sizeof what, "%s N*m: input shaft torque = T1 (N*m)", loads[c]);
    CHECK_REL(out_of(m, out, "input_shaft", "torque"), T2 * rbp / rbg, 1e-6, what);
    CHECK(out_of(m, out, "bearing1", "balls_in_contact") >= 2, "bearing 1 carries on %g balls",
          out_of(m, out, "bearing1", "balls_in_contact"));
    /* the coarse start (32 of the 1,024 configurations) carries the iteration through the
     * contacts' closing; the full solve from scratch finds the same root, in many more
     * iterations of the full average */
    double* y2 = calloc((size_t)m->nstate, sizeof *y2);
    hz_static_options full = so;
    full.coarse_samples = 0;
    hz_static_report rep2;
    CHECK(hz_static_solve(m, d, &full, y2, &rep2, &err) == 0, "gearbox static, no coarse start: %s", err.msg);
    double dq = 0, qmax = 0;
    for (int j = 0; j < m->ndof; j++) dq = fmax(dq, fabs(y[j] - y2[j])), qmax = fmax(qmax, fabs(y2[j]));
    CHECK(rep.coarse_iterations > 0 && rep2.coarse_iterations == 0, "coarse start: %d, %d",
          rep.coarse_iterations, rep2.coarse_iterations);
    CHECK(dq <= 1e-9 * qmax, "%s N*m: the coarse start's root differs by %.3g of %.3g", loads[c], dq, qmax);
    CHECK(3 * rep.iterations < rep2.iterations, "%s N*m: %d full iterations after the coarse start, %d without",
          loads[c], rep.iterations, rep2.iterations);
    printf("  --  %s N*m: coarse start %d + %d full iterations (without: %d); roots agree to %.1e\n", loads[c],
           rep.coarse_iterations, rep.iterations, rep2.iterations, dq / qmax);
    free(y2);
    free(y), free(out);
    hz_data_free(d);
    hz_model_free(m);
  }
}

static void expect_no_equilibrium(const char* model, const hz_override* s, int n,
                                  const char* want) {
  hz_model* m = hzt_model(model, s, n);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  hz_static_options so;
  hz_static_options_default(&so);
  int rc = hz_static_solve(m, d, &so, y, NULL, &err);
  CHECK(rc == HZ_ERR_SOLVER && strstr(err.msg, want), "%s: rc %d, want \"%s\", got \"%s\"", model,
        rc, want, err.msg);
  if (rc == HZ_ERR_SOLVER && strstr(err.msg, want)) printf("  ok  %s: %s\n", model, err.msg);
  free(y);
  hz_data_free(d);
  hz_model_free(m);
}

static void test_no_equilibrium(void) {
  expect_no_equilibrium("tests/models/free_body.lua", NULL, 0,
                        "no equilibrium: 'free.x' can move freely (no stiffness holds it) and "
                        "carries a net load of 10");
  /* a constant-torque drive against a different brake torque */
  expect_no_equilibrium(
      "tests/models/unbalanced_drive.lua", NULL, 0,
      "carries a net torque of -3 N*m (referred to 'r1.theta'): drive and load do not balance");
}

/* Run m from y0 for t_end at fs; every channel. */
static hzt_series run_from(const hz_model* m, const double* y0, double t_end, double fs,
                           double rtol) {
  hz_options o;
  hz_options_default(&o, m);
  o.y0 = y0, o.settle = 0, o.t_end = t_end, o.fs = fs, o.rtol = rtol;
  return hzt_run(m, &o);
}

/* The 24-DOF gearbox at mean mesh stiffness, its dampings cut 20-fold so that neighbouring modes
 * are separate peaks: an impulsive kick on every DOF at the operating point, the response minus
 * the unkicked run, and each mode below 15 kHz as a spectral peak of some channel within the
 * resolution (2 bins) or 0.4 %, whichever is wider: the turning ball sets modulate the bearing
 * stiffness that the linearisation averages, which splits or shifts a few modes by up to 0.35 %
 * (the pinion's lateral mode at 1483 Hz shows as 1478 and 1487 Hz). */
static void test_gearbox_impulse(void) {
  hz_override s[8] = {{"mesh_stiffness", "mean"},
                      {"bearing_zeta", "0.005"},
                      {"mesh_zeta", "0.005"},
                      {"Cs", "15"},
                      {"Ch", "5"},
                      {"Cf1", "0.003"},
                      {"Cf2", "0.075"},
                      {"motor_slope", "0.1"}};
  hz_model* m = hzt_model("models/gearbox_24dof.lua", s, 8);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  double* yk = calloc((size_t)m->nstate, sizeof *yk);
  hz_static_options so;
  hz_static_options_default(&so);
  CHECK(hz_static_solve(m, d, &so, y, NULL, &err) == 0, "gearbox static: %s", err.msg);
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  hz_modes_result r;
  CHECK(hz_modes(m, d, y, &mo, &r, &err) == 0, "gearbox modes: %s", err.msg);
  memcpy(yk, y, (size_t)m->nstate * sizeof *y);
  for (int j = 0; j < m->ndof;
       j++) /* ~0.2 um, ~1e-5 rad of motion: small against the contacts' deflections */
    yk[m->ndof + j] += (m->dof_kind[j] == HZE_ANGLE ? 0.05 : 1e-3) * sin(1.7 * j + 0.3);
  double T = 1.0, fs = 40000;
  hzt_series a = run_from(m, y, T, fs, 1e-8), b = run_from(m, yk, T, fs, 1e-8);
  int nch = m->nchan, found = 0, want = 0;
  hz_spectrum* sp = calloc((size_t)nch, sizeof *sp);
  double* x = malloc((size_t)a.n * sizeof *x);
  for (int c = 0; c < nch; c++) {
    for (long i = 0; i < a.n; i++) x[i] = hzt_at(&b, i, c) - hzt_at(&a, i, c);
    hz_amplitude_spectrum(x, a.n, fs, &sp[c]);
  }
  double df = sp[0].df;
  for (int k = 0; k < r.nmode; k++) {
    if (r.freq_hz[k] >= 15000) continue;
    want++;
    double best = HUGE_VAL;
    int bc = -1;
    for (int c = 0; c < nch; c++) {
      int j0 = (int)floor(r.freq_hz[k] / df + 0.5),
          w = (int)fmax(2, ceil(0.004 * r.freq_hz[k] / df));
      for (int j = j0 - w; j <= j0 + w; j++) {
        if (j < 3 || j + 3 >= sp[c].nbin) continue;
        const double* A = sp[c].amp;
        /* a peak: above its neighbours and well above the spectrum 3 bins to both sides */
        if (A[j] >= A[j - 1] && A[j] >= A[j + 1] && A[j] > 1.5 * A[j - 3] &&
            A[j] > 1.5 * A[j + 3] && fabs(j * df - r.freq_hz[k]) < best)
          best = fabs(j * df - r.freq_hz[k]), bc = c;
      }
    }
    if (bc >= 0) found++;
    CHECK(bc >= 0,
          "gearbox mode %d (%.2f Hz): no peak within 2 bins or 0.4 %% in the impulse response",
          k + 1, r.freq_hz[k]);
  }
  CHECK(want >= 20, "gearbox: %d modes below 15 kHz", want);
  printf(
      "  ok  gearbox at mean mesh stiffness: %d of %d modes below 15 kHz are peaks of the "
      "simulated impulse response (df %.2g Hz)\n",
      found, want, df);
  for (int c = 0; c < nch; c++) hz_spectrum_free(&sp[c]);
  free(sp), free(x), free(y), free(yk);
  hzt_series_free(&a), hzt_series_free(&b);
  hz_modes_free(&r);
  hz_data_free(d);
  hz_model_free(m);
}

/* H(f) of the linearisation against the Fourier transform of a simulated response to a unit
 * impulse (a velocity step 1/m on the input DOF), the unkicked run subtracted. */
static void frf_vs_impulse(const char* model, const hz_override* s, int n, const char* in,
                           const char* out_dof, const char* chan, double impulse, double T,
                           double fs, double f0, double f1, double tol, int of_peak) {
  hz_model* m = hzt_model(model, s, n);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  double* yk = calloc((size_t)m->nstate, sizeof *yk);
  hz_static_options so;
  hz_static_options_default(&so);
  CHECK(hz_static_solve(m, d, &so, y, NULL, &err) == 0, "%s static: %s", model, err.msg);
  hz_linearization lin;
  CHECK(hz_linearize(m, d, y, &so.point, &lin, &err) == 0, "%s: %s", model, err.msg);
  int di = -1, dout = -1;
  for (int j = 0; j < m->ndof; j++) {
    if (strcmp(m->dof_name[j], in) == 0) di = j;
    if (strcmp(m->dof_name[j], out_dof) == 0) dout = j;
  }
  memcpy(yk, y, (size_t)m->nstate * sizeof *y);
  yk[m->ndof + di] += impulse / m->dof_mass[di];
  hzt_series a = run_from(m, y, T, fs, 1e-10), b = run_from(m, yk, T, fs, 1e-10);
  int c = hzt_channel(m, chan);
  enum { NF = 40 };
  double f[NF], re[NF], im[NF], worst = 0, fw = 0;
  for (int k = 0; k < NF; k++) f[k] = f0 + (f1 - f0) * k / (NF - 1);
  CHECK(hz_frf(m, &lin, di, dout, f, NF, re, im, &err) == 0, "frf: %s", err.msg);
  double peak = 0;
  for (int k = 0; k < NF; k++) peak = fmax(peak, hypot(re[k], im[k]));
  for (int k = 0; k < NF; k++) {
    double complex h = 0;
    double w = 2 * M_PI * f[k];
    for (long i = 0; i < a.n; i++) { /* trapezoid from t = 0 */
      double v = (hzt_at(&b, i, c) - hzt_at(&a, i, c)) / impulse;
      h += (i == 0 ? 0.5 : 1.0) * v * cexp(-I * w * a.t[i]);
    }
    h /= fs;
    /* pointwise, or against the largest accelerance in the band (where the response is tiny, the
     * bearings' ball-pass modulation, which the linearisation averages out, dominates) */
    double e = cabs(h - (re[k] + I * im[k])) / (of_peak ? peak : cabs(re[k] + I * im[k]));
    if (e > worst) worst = e, fw = f[k];
  }
  CHECK(worst < tol,
        "%s: FRF %s -> %s off the transform of the impulse response by %.3g at %.1f Hz", model, in,
        out_dof, worst, fw);
  if (worst < tol)
    printf(
        "  ok  %s: FRF %s -> %s = FFT of the simulated impulse response within %.2g%s (%g-%g Hz; "
        "worst at %.0f Hz)\n",
        model, in, out_dof, worst, of_peak ? " of the peak" : "", f0, f1, fw);
  hz_linearization_free(&lin);
  hzt_series_free(&a), hzt_series_free(&b);
  free(y), free(yk);
  hz_data_free(d);
  hz_model_free(m);
}

int main(void) {
  test_two_dof();
  test_torsion_chain();
  test_damping();
  test_degenerate();
  test_static_gearbox();
  test_prescribed_speed();
  test_no_equilibrium();
  hz_override c20[1] = {{"c", "20"}};
  frf_vs_impulse("models/examples/two_mass.lua", c20, 1, "m1.x", "m2.x", "a2", 1.0, 4.0, 10000, 2,
                 60, 1e-3, 0);
  hz_override mean[1] = {{"mesh_stiffness", "mean"}};
  frf_vs_impulse("models/gearbox_24dof.lua", mean, 1, "outer1.y", "outer2.y", "h2_acc_y", 1e-5, 0.3,
                 40000, 200, 8000, 0.03, 1);
  test_gearbox_impulse();
  return hzt_finish();
}
