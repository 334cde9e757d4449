/*
 * test_recovery.c — a run that meets a true discontinuity goes on (engine/solve/solve.c,
 * "Recovery"), and the `rect` pit's C1 edges (elements/rolling_bearing.h) spare the integrator
 * the discontinuity in the first place.
 *
 * The case: the bearing rig with slip, unbalance and misalignment and an outer-race pit, one seed
 * of many.  With the pit as an exact step (`defect_profile = step`) CVODE's last good step ends
 * 3 ps before a ball reaches the pit's edge, where the journal's acceleration jumps from -0.34 to
 * -1499 m/s^2; 7 error-test failures do not shrink the step enough, and the run used to stop
 * there.  It now restarts once at that time and finishes; with `rect` it needs no restart.
 */
#include "rolling_bearing.h"
#include "test_util.h"

/* The rect pit's drop across its edges: continuous, its derivative the one the Jacobian uses,
 * and the pit as wide (the same area under the drop) as the step it replaces. */
static void pit_edges(void) {
  hzb_pit p = {HZB_PROFILE_RECT, 0, 0, 0.0075777, 4.0e-6, 0.0, 1.0};
  double w = HZB_PIT_EDGE * p.half, lo = -(p.half + 2 * w), dx = w / 1000, rate = 0.407;
  double jump = 0, area = 0, worst_d = 0, prev = 0;
  int n = (int)ceil(2 * -lo / dx);
  for (int i = 0; i <= n; i++) {
    double x = lo + i * dx, h = 0, dh = 0, hp = 0, hm = 0, d1, d2;
    hzb_pit_depth(&p, x, rate, &h, &dh);
    if (i) jump = fmax(jump, fabs(h - prev));
    prev = h;
    area += h * dx;
    if (hzb_pit_depth(&p, x + 1e-3 * dx, rate, &hp, &d1) &&
        hzb_pit_depth(&p, x - 1e-3 * dx, rate, &hm, &d2))
      worst_d = fmax(worst_d, fabs(dh - rate * (hp - hm) / (2e-3 * dx)) / (rate * p.drop / w));
  }
  CHECK(jump < 2e-3 * p.drop,
        "rect: the drop jumps by %g of its depth between neighbours %g rad apart", jump / p.drop,
        dx);
  CHECK(worst_d < 1e-5, "rect: d(drop)/d(shaft angle) off its difference quotient by %g", worst_d);
  CHECK_REL(area, 2 * p.half * p.drop, 1e-6, "rect: area under the drop (m rad)");
  double h0 = 1, h1 = 0, dh;
  CHECK(!hzb_pit_depth(&p, p.half + w, rate, &h0, &dh) &&
            hzb_pit_depth(&p, p.half - w, rate, &h1, &dh) && h1 == p.drop,
        "rect: the ramp spans +-%g of the half-width about the edge", HZB_PIT_EDGE);
  p.profile = HZB_PROFILE_STEP; /* the exact step stays a step */
  double hs = 0;
  CHECK(hzb_pit_depth(&p, p.half, rate, &hs, &dh) && hs == p.drop &&
            !hzb_pit_depth(&p, p.half * (1 + 1e-12), rate, &hs, &dh),
        "step: not the exact step at the edge");
}

static const hz_override base[] = {
    {"bearing", "6205"},
    {"speed_rpm", "1781.9889470689284"},
    {"defect", "outer"},
    {"defect_width_mm", "0.356"},
    {"slip", "0.018677910283957776"},
    {"seed", "797121475"},
    {"unbalance_g_mm", "7.4269972877515995"},
    {"misalignment_um", "47.39644570949626"},
    {"defect_profile", "rect"},
};
enum { NBASE = sizeof base / sizeof *base };

typedef struct outcome {
  int rc;
  char msg[1024];
  hz_stats st;
  hzt_series s;
} outcome;

static outcome run(const char* profile, int restarts) {
  hz_override sets[NBASE];
  memcpy(sets, base, sizeof sets);
  sets[NBASE - 1].value = profile;
  hz_model* m = hzt_model("models/bearing_rig.lua", sets, NBASE);
  hz_options o;
  hz_options_default(&o, m);
  o.t_end = 1.0;
  o.settle = 0.2;
  o.fs = 12000;
  o.restarts = restarts;
  outcome r = {0};
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  r.rc = d ? hz_run(m, d, &o, hzt_collect, &r.s, &err) : -1;
  snprintf(r.msg, sizeof r.msg, "%s", err.msg);
  if (d) r.st = *hz_data_stats(d);
  hz_data_free(d);
  hz_model_free(m);
  return r;
}

int main(void) {
  pit_edges();
  outcome step = run("step", 3);
  CHECK(step.rc == 0, "the exact step: the run stopped: %s", step.msg);
  CHECK(step.st.recoveries == 1, "the exact step: %ld recoveries, want 1", step.st.recoveries);
  CHECK(step.st.fallback == 0, "the exact step: handed over to IDA at t = %g s",
        step.st.fallback_t);
  CHECK(fabs(step.st.recovery_t - 0.857288519) < 1e-6,
        "the exact step: recovery at t = %.9g s, want 0.857288519", step.st.recovery_t);
  CHECK(step.s.n == 12000, "the exact step: %ld samples, want 12000", step.s.n);
  printf("  --  exact step: %ld recovery at t = %.9f s, %ld samples\n", step.st.recoveries,
         step.st.recovery_t, step.s.n);

  /* the same inputs recover the same way: bit-identical output */
  outcome again = run("step", 3);
  int same = again.rc == 0 && again.s.n == step.s.n &&
             again.st.recoveries == step.st.recoveries &&
             !memcmp(again.s.v, step.s.v,
                     (size_t)step.s.n * (size_t)step.s.nchan * sizeof(double));
  CHECK(same, "the exact step, run twice: the outputs differ");

  outcome rect = run("rect", 3);
  CHECK(rect.rc == 0, "rect: the run stopped: %s", rect.msg);
  CHECK(rect.st.recoveries == 0, "rect: %ld recoveries, want 0 (its edges are C1)",
        rect.st.recoveries);
  /* the result: the step and the C1 edges give the same signal but within the edges' 0.2 us, so
   * all samples but the few that fall on an edge agree closely */
  if (rect.rc == 0 && step.rc == 0 && rect.s.n == step.s.n) {
    int c = 0; /* the `sensor` channel: the test housing's acceleration */
    double ss = 0, sd = 0;
    long off = 0;
    for (long i = 0; i < rect.s.n; i++) {
      double a = hzt_at(&step.s, i, c), b = hzt_at(&rect.s, i, c);
      ss += a * a;
      if (fabs(a - b) > 1.0) off++; /* m/s^2, of an RMS of ~35 */
      else sd += (a - b) * (a - b);
    }
    double rel = sqrt(sd / ss);
    CHECK(off <= 3 && rel < 1e-3,
          "rect vs step: %ld samples off by > 1 m/s^2, the rest %.3g RMS apart", off, rel);
    printf("  --  rect vs exact step: %ld samples off by > 1 m/s^2, the others %.2g RMS apart\n",
           off, rel);
  }
  /* no restart allowed: IDA takes over from the last good time and finishes the same signal */
  outcome ida = run("step", 0);
  CHECK(ida.rc == 0, "IDA at once: the run stopped: %s", ida.msg);
  CHECK(ida.st.recoveries == 1 && ida.st.fallback == 1 &&
            fabs(ida.st.fallback_t - 0.857288519) < 1e-6,
        "IDA at once: %ld recoveries, fallback %d at t = %.9g s, want 1, 1 at 0.857288519 s",
        ida.st.recoveries, ida.st.fallback, ida.st.fallback_t);
  if (ida.rc == 0 && step.rc == 0 && ida.s.n == step.s.n) {
    double ss = 0, sd = 0, big = 0;
    for (long i = 0; i < ida.s.n; i++) {
      double a = hzt_at(&step.s, i, 0), b = hzt_at(&ida.s, i, 0);
      ss += a * a, sd += (a - b) * (a - b), big = fmax(big, fabs(a - b));
    }
    CHECK(sqrt(sd / ss) < 1e-3, "IDA vs CVODE restarted: %.3g RMS apart (largest %g m/s^2)",
          sqrt(sd / ss), big);
    printf("  --  IDA from t = %.9f s vs CVODE restarted: %.2g RMS apart\n", ida.st.fallback_t,
           sqrt(sd / ss));
  }
  /* no recovery: the failure names its time and the state that went bad */
  outcome none = run("step", -1);
  const char* want = "CVODE failed at t = 0.857288519 s (flag -3): repeated error-test failures (a "
                     "discontinuity or a blow-up); largest local error in v[journal_test.y] (body "
                     "'journal_test')";
  CHECK(none.rc == HZ_ERR_SOLVER && strcmp(none.msg, want) == 0 && none.st.recoveries == 0,
        "no recovery: rc %d, message \"%s\"", none.rc, none.msg);
  hzt_series_free(&ida.s);
  hzt_series_free(&none.s);
  hzt_series_free(&step.s);
  hzt_series_free(&again.s);
  hzt_series_free(&rect.s);
  return hzt_finish();
}
