/*
 * test_gearbox.c — the reference model against the paper's results (physics.md 6), on short runs
 * (0.4 s recorded after 0.1 s settling, 2.5 Hz resolution).  Faults are judged against the
 * healthy run of the same model, never against a spectrum's median (6, item 1).  The cases run
 * on two threads, one hz_data each, which is also how users parallelise.
 */
#include <pthread.h>

#include "hertz_analysis.h"
#include "test_util.h"

typedef struct run_case {
  const char* name;
  hz_override sets[6];
  int nset;
  hz_model* m;
  hzt_series s;
  hz_spectrum spec, env;
  hz_signal_stats st;
} run_case;

static run_case cases[] = {
    {.name = "healthy", .sets = {{0}}, .nset = 0},
    {.name = "outer", .sets = {{"defect", "outer"}}, .nset = 1},
    {.name = "inner 0.2 mm", .sets = {{"defect", "inner"}, {"defect_width_mm", "0.2"}}, .nset = 2},
    {.name = "outer 1000 rpm", .sets = {{"defect", "outer"}, {"speed_rpm", "1000"}}, .nset = 2},
    {.name = "outer 2000 rpm", .sets = {{"defect", "outer"}, {"speed_rpm", "2000"}}, .nset = 2},
    {.name = "outer 0.2 mm", .sets = {{"defect", "outer"}, {"defect_width_mm", "0.2"}}, .nset = 2},
    {.name = "outer 1.0 mm", .sets = {{"defect", "outer"}, {"defect_width_mm", "1.0"}}, .nset = 2},
    {.name = "outer 70 N*m", .sets = {{"defect", "outer"}, {"load_Nm", "70"}}, .nset = 2},
    {.name = "inner 0.2 mm + spall", .sets = {{"defect", "inner"}, {"defect_width_mm", "0.2"}, {"spall", "true"}}, .nset = 3},
};
enum { HEALTHY, OUTER, INNER, OUTER1000, OUTER2000, W02, W10, LOAD70, COMBINED, NCASE };

static int next_case;
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;

static void* worker(void* arg) {
  (void)arg;
  for (;;) {
    pthread_mutex_lock(&lock);
    int i = next_case++;
    pthread_mutex_unlock(&lock);
    if (i >= NCASE) return NULL;
    hz_options o;
    hz_options_default(&o, cases[i].m);
    o.t_end = 0.4;
    o.settle = 0.1;
    cases[i].s = hzt_run(cases[i].m, &o);
  }
}

static double env_at(int c, double f) { return hz_spectrum_peak(&cases[c].env, f, 1, NULL); }
static double spec_at(int c, double f) { return hz_spectrum_peak(&cases[c].spec, f, 1, NULL); }

/* characteristic frequencies of bearing 1 (6304) at a speed */
static void bearing1(double rpm, double* fr, double* bpfo, double* bpfi, double* ftf, double* bsf) {
  double g = 8.0 / 36.0;
  *fr = rpm / 60;
  *ftf = 0.5 * *fr * (1 - g);
  *bpfo = 9 * *ftf;
  *bpfi = 4.5 * *fr * (1 + g);
  *bsf = 36.0 / (2 * 8.0) * *fr * (1 - g * g);
}

/* impacts: maxima of |x| above thr, at least 2 ms apart */
static int impacts(const run_case* c, int ch, double thr) {
  int n = 0;
  double last = -1;
  for (long i = 1; i + 1 < c->s.n; i++) {
    double a = fabs(hzt_at(&c->s, i, ch));
    if (a > thr && a >= fabs(hzt_at(&c->s, i - 1, ch)) && a >= fabs(hzt_at(&c->s, i + 1, ch)) &&
        (last < 0 || c->s.t[i] - last > 2e-3)) {
      n++;
      last = c->s.t[i];
    }
  }
  return n;
}

int main(void) {
  for (int i = 0; i < NCASE; i++) cases[i].m = hzt_model("models/gearbox_24dof.lua", cases[i].sets, cases[i].nset);
  CHECK(cases[0].m->ndof == 24, "the reference model has %d DOFs, want 24", cases[0].m->ndof);
  pthread_t th[2];
  for (int t = 0; t < 2; t++) pthread_create(&th[t], NULL, worker, NULL);
  for (int t = 0; t < 2; t++) pthread_join(th[t], NULL);
  int ch = hzt_channel(cases[0].m, "sensor");
  for (int i = 0; i < NCASE; i++) {
    run_case* c = &cases[i];
    double* x = malloc((size_t)c->s.n * sizeof *x);
    for (long k = 0; k < c->s.n; k++) x[k] = hzt_at(&c->s, k, ch);
    hz_amplitude_spectrum(x, c->s.n, 20000, &c->spec);
    hz_envelope_spectrum(x, c->s.n, 20000, 1500, 2000, &c->env);
    hz_signal_statistics(x, c->s.n, &c->st);
    free(x);
  }
  double fr, bpfo, bpfi, ftf, bsf, gmf = 23 * 25.0, df = cases[0].env.df;
  bearing1(1500, &fr, &bpfo, &bpfi, &ftf, &bsf);

  /* 1. healthy: GMF and its harmonics dominate the spectrum */
  {
    const hz_spectrum* s = &cases[HEALTHY].spec;
    int top[3] = {0, 0, 0};
    for (int k = 2; k + 1 < s->nbin; k++) {
      if (s->amp[k] < s->amp[k - 1] || s->amp[k] < s->amp[k + 1]) continue; /* peaks only */
      int p = 3;
      while (p > 0 && (top[p - 1] == 0 || s->amp[k] > s->amp[top[p - 1]])) p--;
      if (p < 3) {
        for (int q = 2; q > p; q--) top[q] = top[q - 1];
        top[p] = k;
      }
    }
    for (int p = 0; p < 3; p++) {
      double f = top[p] * df, h = f / gmf;
      CHECK(fabs(h - floor(h + 0.5)) * gmf <= df && floor(h + 0.5) >= 1,
            "healthy: spectral line %d at %.1f Hz is not a GMF harmonic", p + 1, f);
    }
    printf("  --  healthy: the three strongest lines are GMF harmonics: %.0f, %.0f, %.0f Hz\n",
           top[0] * df, top[1] * df, top[2] * df);
  }
  /* 2. outer race, bearing 1 */
  {
    double lines[6] = {fr, ftf, bpfo, bpfi, bsf, 2 * bsf};
    const char* names[6] = {"fr", "FTF", "BPFO", "BPFI", "BSF", "2BSF"};
    int best = 0;
    for (int k = 1; k < 6; k++) if (env_at(OUTER, lines[k]) > env_at(OUTER, lines[best])) best = k;
    CHECK(best == 2, "outer: the strongest characteristic envelope line is %s, not BPFO", names[best]);
    double r1 = env_at(OUTER, bpfo) / env_at(HEALTHY, bpfo), r2 = env_at(OUTER, 2 * bpfo) / env_at(HEALTHY, 2 * bpfo);
    double r3 = env_at(OUTER, 3 * bpfo) / env_at(HEALTHY, 3 * bpfo);
    CHECK(r1 > 10 && r2 > 5 && r3 > 5, "outer: BPFO x%.1f, 2x x%.1f, 3x x%.1f the healthy amplitude", r1, r2, r3);
    double sl = spec_at(OUTER, gmf - bpfo) / spec_at(HEALTHY, gmf - bpfo);
    double sh = spec_at(OUTER, gmf + bpfo) / spec_at(HEALTHY, gmf + bpfo);
    CHECK(sl > 5 && sh > 5, "outer: GMF -+ BPFO sidebands x%.1f, x%.1f the healthy amplitude", sl, sh);
    printf("  --  outer: BPFO strongest, x%.0f healthy (2x x%.0f, 3x x%.0f); GMF-+BPFO x%.0f/x%.0f\n", r1, r2, r3, sl, sh);
  }
  /* 3. inner race */
  {
    double ri = env_at(INNER, bpfi) / env_at(HEALTHY, bpfi), rf = env_at(INNER, fr) / env_at(HEALTHY, fr);
    double rl = env_at(INNER, bpfi - fr) / env_at(HEALTHY, bpfi - fr), rh = env_at(INNER, bpfi + fr) / env_at(HEALTHY, bpfi + fr);
    CHECK(ri > 5 && rf > 10 && rl > 5 && rh > 5, "inner: BPFI x%.1f, fr x%.1f, BPFI-fr x%.1f, BPFI+fr x%.1f healthy", ri, rf, rl, rh);
    printf("  --  inner: BPFI x%.0f, fr x%.0f, BPFI-+fr x%.0f/x%.0f healthy\n", ri, rf, rl, rh);
  }
  /* 5. speed: the defect line moves with speed, within one bin */
  {
    int cs[3] = {OUTER1000, OUTER, OUTER2000};
    double rpm[3] = {1000, 1500, 2000};
    for (int k = 0; k < 3; k++) {
      double f1, f2, f3, f4, f5;
      bearing1(rpm[k], &f1, &f2, &f3, &f4, &f5);
      const hz_spectrum* e = &cases[cs[k]].env;
      int best = 0;
      for (int b = (int)(0.8 * f2 / df); b <= (int)(1.2 * f2 / df) + 1; b++)
        if (!best || e->amp[b] > e->amp[best]) best = b;
      CHECK(fabs(best * df - f2) <= df, "%.0f rpm: envelope peak %.2f Hz, BPFO %.2f Hz", rpm[k], best * df, f2);
      printf("  --  %.0f rpm: envelope peak at %.2f Hz, BPFO %.2f Hz\n", rpm[k], best * df, f2);
    }
  }
  /* 3-4. trends with width and load */
  {
    double a02 = env_at(W02, bpfo), a03 = env_at(OUTER, bpfo), a10 = env_at(W10, bpfo);
    CHECK(a02 < a03 && a03 < a10, "width 0.2/0.3/1.0 mm: BPFO %.4g, %.4g, %.4g should grow", a02, a03, a10);
    double l70 = env_at(LOAD70, bpfo);
    CHECK(l70 > a03 && cases[LOAD70].st.rms > cases[OUTER].st.rms,
          "load 20 -> 70 N*m: BPFO %.4g -> %.4g, RMS %.4g -> %.4g should grow", a03, l70, cases[OUTER].st.rms, cases[LOAD70].st.rms);
    printf("  --  BPFO grows with width (%.3g, %.3g, %.3g) and load (%.3g -> %.3g; RMS %.3g -> %.3g)\n", a02, a03, a10,
           a03, l70, cases[OUTER].st.rms, cases[LOAD70].st.rms);
  }
  /* 6. inner defect + spall: more impacts than the inner defect alone */
  {
    double thr = 5 * cases[HEALTHY].st.rms;
    int ni = impacts(&cases[INNER], ch, thr), nc = impacts(&cases[COMBINED], ch, thr);
    CHECK(nc > ni, "combined: %d impacts vs %d for the inner defect alone", nc, ni);
    printf("  --  impacts above 5x healthy RMS in 0.4 s: inner %d, inner + spall %d\n", ni, nc);
  }
  for (int i = 0; i < NCASE; i++) {
    hzt_series_free(&cases[i].s);
    hz_spectrum_free(&cases[i].spec);
    hz_spectrum_free(&cases[i].env);
    hz_model_free(cases[i].m);
  }
  return hzt_finish();
}
