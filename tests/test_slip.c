/*
 * test_slip.c — the random slip of rolling bearings (physics.md 12.1): the process itself (RMS,
 * periodicity, smoothness, seeding), and what it does to a measured line — the BPFO line of the
 * rig's envelope spectrum is broadened by about the slip fraction and stays centred on BPFO.
 */
#include "hertz_analysis.h"
#include "internal.h"
#include "slip_process.h"
#include "test_util.h"

static void test_process(void) {
  hzb_slip p, q, r;
  CHECK(hzb_slip_walk(&p, 0.02, 10, hzb_slip_seed(7, "b", 0)) == 0, "walk: out of memory");
  CHECK(hzb_slip_walk(&q, 0.02, 10, hzb_slip_seed(7, "b", 0)) == 0, "walk: out of memory");
  CHECK(hzb_slip_walk(&r, 0.02, 10, hzb_slip_seed(8, "b", 0)) == 0, "walk: out of memory");
  CHECK(p.n > 0 && memcmp(p.val, q.val, (size_t)p.n * sizeof *p.val) == 0,
        "same seed, different tables");
  CHECK(memcmp(p.val, r.val, (size_t)p.n * sizeof *p.val) != 0, "different seeds, same table");
  /* the speed fluctuation u = dpsi/dtheta has RMS = slip over a period, mean 0 */
  double s2 = 0, s1 = 0, fd = 0, d, dmax = 0;
  int n = 200000;
  for (int i = 0; i < n; i++) {
    double th = p.period * (i + 0.5) / n;
    hzb_slip_eval(&p, th, &d);
    s2 += d * d, s1 += d;
    double e = 1e-4, dp, dm;
    double f = (hzb_slip_eval(&p, th + e, &dp) - hzb_slip_eval(&p, th - e, &dm)) / (2 * e);
    fd = fmax(fd, fabs(f - d));
    dmax = fmax(dmax, fabs(d));
  }
  CHECK_REL(sqrt(s2 / n), 0.02, 0.01, "walk: RMS cage-speed fluctuation = slip");
  CHECK(fabs(s1 / n) < 1e-4, "walk: mean speed fluctuation %.3g, want 0", s1 / n);
  CHECK(fd < 1e-6 * dmax, "walk: derivative off its finite difference by %.3g (of %.3g)", fd, dmax);
  double d0, d1;
  CHECK(hzb_slip_eval(&p, 0.0, &d0) == 0.0, "walk: psi(0) = %.3g, want 0",
        hzb_slip_eval(&p, 0.0, &d0));
  double a = hzb_slip_eval(&p, 1.234, &d0), b = hzb_slip_eval(&p, 1.234 + p.period, &d1);
  CHECK(fabs(a - b) < 1e-12 && fabs(d0 - d1) < 1e-12, "walk: not periodic: %.17g vs %.17g", a, b);
  b = hzb_slip_eval(&p, 1.234 - 3 * p.period, &d1);
  CHECK(fabs(a - b) < 1e-11, "walk: negative angles: %.17g vs %.17g", a, b);
  hzb_slip j;
  CHECK(hzb_slip_jitter(&j, 0.01, 1.0, 3) == 0, "jitter: out of memory");
  s2 = 0;
  for (int i = 0; i < n; i++) s2 += pow(hzb_slip_eval(&j, j.period * (i + 0.5) / n, &d), 2);
  CHECK_REL(sqrt(s2 / n), 0.01, 0.01, "jitter: RMS ball wander (rad)");
  hzb_slip z = {0};
  CHECK(hzb_slip_eval(&z, 5.0, &d) == 0.0 && d == 0.0, "an empty process must be 0");
  hzb_slip_free(&p), hzb_slip_free(&q), hzb_slip_free(&r), hzb_slip_free(&j);
}

/* centroid and RMS width of the power of an envelope line within +-W of f0 */
static void line(const hz_spectrum* s, double f0, double W, double* c, double* w) {
  double p0 = 0, p1 = 0, p2 = 0;
  for (int k = (int)((f0 - W) / s->df); k <= (int)((f0 + W) / s->df); k++) {
    double p = s->amp[k] * s->amp[k], f = k * s->df;
    p0 += p, p1 += p * f, p2 += p * f * f;
  }
  *c = p1 / p0;
  *w = sqrt(fmax(p2 / p0 - *c * *c, 0));
}

static hz_spectrum rig_envelope(const char* slip, double* bpfo) {
  hz_override sets[2] = {{"defect", "outer"}, {"slip", slip}};
  hz_model* m = hzt_model("models/bearing_rig.lua", sets, 2);
  hz_options o;
  hz_options_default(&o, m);
  o.t_end = 8.0, o.fs = 12000;
  hzt_series s = hzt_run(m, &o);
  int c = hzt_channel(m, "sensor");
  double* x = malloc((size_t)s.n * sizeof *x);
  for (long i = 0; i < s.n; i++) x[i] = hzt_at(&s, i, c);
  hz_spectrum e;
  CHECK(hz_envelope_spectrum(x, s.n, o.fs, 1500, 5000, &e) == 0, "envelope failed");
  double fr = 1500.0 / 60, g = 7.94 / 39.04;
  *bpfo = 0.5 * 9 * fr * (1 - g);
  free(x);
  hzt_series_free(&s);
  hz_model_free(m);
  return e;
}

static void test_line(void) {
  double bpfo, c0, w0, c1, w1;
  hz_spectrum e0 = rig_envelope("0", &bpfo), e1 = rig_envelope("0.02", &bpfo);
  double W = 0.05 * bpfo; /* +-2.5 slip widths, and the band of the speed fluctuation */
  line(&e0, bpfo, W, &c0, &w0);
  line(&e1, bpfo, W, &c1, &w1);
  /* what this realisation of the slip predicts: the instantaneous BPFO is
   * BPFO (1 + u(theta)), u = dpsi/dtheta over the shaft angles of the record (0.1-8.1 s), and
   * the spectrum's power moments are its moments weighted by the square of the Hann window */
  hzb_slip p;
  hzb_slip_walk(&p, 0.02, 10, hzb_slip_seed(1, "bearing_test", 0));
  double s0 = 0, s1 = 0, s2 = 0, d;
  int n = 20000;
  for (int i = 0; i < n; i++) {
    double x = (i + 0.5) / n, w = pow(sin(M_PI * x), 4);
    hzb_slip_eval(&p, 2 * M_PI * 25 * (0.1 + 8.0 * x), &d);
    s0 += w, s1 += w * d, s2 += w * d * d;
  }
  double mean = s1 / s0, sd = sqrt(s2 / s0 - mean * mean);
  hzb_slip_free(&p);
  printf(
      "  --  BPFO %.3f Hz: no slip centre %.3f width %.3f Hz; slip 0.02 centre %.3f width %.3f Hz "
      "(%.4f of BPFO); this realisation: mean %+.4f, RMS %.4f\n",
      bpfo, c0, w0, c1, w1, w1 / bpfo, mean, sd);
  CHECK(w0 < 0.002 * bpfo, "no slip: the line is %.3f Hz wide, want < 0.2 %% of BPFO", w0);
  CHECK_REL(c0, bpfo, 2e-4, "no slip: line centre = BPFO (Hz)");
  /* about the slip fraction, whatever the realisation */
  CHECK(w1 > 0.5 * 0.02 * bpfo && w1 < 1.5 * 0.02 * bpfo,
        "slip 0.02: line width %.3f Hz, want %.3f +- 50 %%", w1, 0.02 * bpfo);
  CHECK_REL(c1, bpfo, 0.005,
            "slip 0.02: line centre stays at BPFO within a quarter of the slip (Hz)");
  /* and exactly what this realisation's speed fluctuation predicts */
  CHECK_REL(w1, sd * bpfo, 0.1,
            "slip 0.02: width = RMS of this realisation's BPFO fluctuation (Hz)");
  CHECK_REL(c1, bpfo * (1 + mean), 3e-4, "slip 0.02: centre = BPFO (1 + mean fluctuation) (Hz)");
  hz_spectrum_free(&e0), hz_spectrum_free(&e1);
}

/* a ball defect's impacts jitter with the cage: the intervals between the pit's meetings with a
 * race (the `balls_on_defect` output switching on, twice a spin revolution) spread by ~ slip */
static double ball_interval_spread(const char* slip, double* mean) {
  hz_override sets[3] = {{"defect", "ball"}, {"slip", slip}, {"defect_width_mm", "0.5"}};
  hz_model* m = hzt_model("models/bearing_rig.lua", sets, 3);
  hz_options o;
  hz_options_default(&o, m);
  o.t_end = 2.0, o.fs = 40000;
  hzt_series s = hzt_run(m, &o);
  int c = hzt_channel(m, "test_on_defect");
  double t[2048], s1 = 0, s2 = 0;
  int n = 0;
  for (long i = 1; i < s.n && n < 2048; i++)
    if (hzt_at(&s, i - 1, c) == 0 && hzt_at(&s, i, c) > 0) t[n++] = s.t[i];
  for (int i = 1; i < n; i++) s1 += t[i] - t[i - 1], s2 += (t[i] - t[i - 1]) * (t[i] - t[i - 1]);
  *mean = s1 / (n - 1);
  hzt_series_free(&s);
  hz_model_free(m);
  return sqrt(s2 / (n - 1) - *mean * *mean) / *mean;
}

static void test_ball_jitter(void) {
  double m0, m1, r0 = ball_interval_spread("0", &m0), r1 = ball_interval_spread("0.02", &m1);
  double want = 1.0 / (2 * 58.9187); /* half a spin revolution at 1500 rpm: 1 / 2BSF */
  printf(
      "  --  ball defect: impact interval %.4f ms (1/2BSF %.4f ms), spread %.4f without slip, %.4f "
      "with 0.02\n",
      1e3 * m0, 1e3 * want, r0, r1);
  CHECK_REL(m0, want, 2e-3, "ball defect without slip: mean impact interval = 1/2BSF (s)");
  CHECK(r0 < 0.005, "ball defect without slip: intervals spread by %.4f, want < 0.5 %% (sampling)",
        r0);
  CHECK(r1 > 0.01 && r1 < 0.04, "ball defect with slip 0.02: intervals spread by %.4f, want ~0.02",
        r1);
}

int main(void) {
  test_process();
  test_line();
  test_ball_jitter();
  return hzt_finish();
}
