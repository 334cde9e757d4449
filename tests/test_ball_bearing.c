/*
 * test_ball_bearing.c — the ball_bearing element against physics.md 3 and 7:
 * contact stiffness (Harris, Hamrock-Brewe), Stribeck statics, energy with frozen balls,
 * defect-passing kinematics, envelope spectra of the rig at two speeds, the FD Jacobian inside
 * and outside defects, and clear errors for impossible bearings.
 */
#include <unistd.h>

#include "hertz_analysis.h"
#include "internal.h"
#include "test_util.h"

double hze_ball_bearing_stiffness(double db, double dm, double alpha, double fi, double fo,
                                  double E, double nu, int method, double* ki, double* ko);

static void test_stiffness(void) {
  struct { const char* name; double db, dm; } b[3] = {
      {"6304", 8e-3, 36e-3}, {"6207", 9.2e-3, 53.5e-3}, {"6205", 7.94e-3, 39.04e-3}};
  for (int i = 0; i < 3; i++) {
    double ki, ko, ki2, ko2;
    double kh = hze_ball_bearing_stiffness(b[i].db, b[i].dm, 0, 0.52, 0.52, 206e9, 0.3, 0, &ki, &ko);
    double kb = hze_ball_bearing_stiffness(b[i].db, b[i].dm, 0, 0.52, 0.52, 206e9, 0.3, 1, &ki2, &ko2);
    CHECK(kh > 0.85e10 && kh < 1.05e10, "%s: Harris K = %.4g N/m^1.5, physics.md 3.1 says 0.9-1.0e10", b[i].name, kh);
    CHECK(fabs(kb - kh) < 0.02 * kh, "%s: Hamrock-Brewe %.4g vs Harris %.4g", b[i].name, kb, kh);
    /* the convex inner race concentrates the contact: the inner contact is the softer one */
    CHECK(ki < ko, "%s: inner contact %.4g should be softer than outer %.4g", b[i].name, ki, ko);
    CHECK_REL(pow(pow(ki, -2.0 / 3) + pow(ko, -2.0 / 3), -1.5), kh, 1e-12, "series combination of ki, ko");
    printf("  --  %s  K = %.4g N/m^1.5 (Harris), %.4g (Hamrock-Brewe, %+.2f%%)\n", b[i].name, kh,
           kb, 100 * (kb - kh) / kh);
  }
}

static hzt_series run_static(const char* load, const char* clearance, double* qmax, double* fy,
                             int* balls) {
  hz_override sets[2] = {{"load_N", load}, {"clearance_um", clearance}};
  hz_model* m = hzt_model("tests/models/bearing_static.lua", sets, 2);
  hz_options o;
  hz_options_default(&o, m);
  o.rtol = 1e-8;
  hzt_series s = hzt_run(m, &o);
  long last = s.n - 1;
  *fy = hzt_at(&s, last, 0);
  *qmax = hzt_at(&s, last, 1);
  *balls = (int)hzt_at(&s, last, 2);
  hz_model_free(m);
  return s;
}

static void test_statics(void) {
  double q0, fy0, q1, fy1;
  int n0, n1;
  hzt_series a = run_static("2000", "0", &q0, &fy0, &n0);
  hzt_series b = run_static("2000", "20", &q1, &fy1, &n1);
  /* the outer race receives the load: sum Q_i sin(phi_i) = -F */
  CHECK_REL(-fy0, 2000.0, 1e-5, "zero clearance: sum of ball loads balances F (N)");
  CHECK_REL(-fy1, 2000.0, 1e-5, "20 um clearance: sum of ball loads balances F (N)");
  /* Stribeck: Qmax ~ 4.37 F / Nb for zero clearance */
  CHECK_REL(q0, 4.37 * 2000.0 / 9, 0.03, "zero clearance: most loaded ball ~ 4.37 F/Nb (N)");
  CHECK(n0 == 5, "zero clearance: %d balls loaded, expected 5 (a ball at the bottom)", n0);
  CHECK(n1 < n0 && q1 > q0, "with clearance fewer balls (%d vs %d) carry more (%.1f vs %.1f N)", n1, n0, q1, q0);
  printf("  --  20 um clearance: %d balls, Qmax %.1f N = %.2f F/Nb\n", n1, q1, q1 * 9 / 2000);
  hzt_series_free(&a);
  hzt_series_free(&b);
}

static void test_energy(void) {
  hz_override sets[4] = {{"zeta", "0"}, {"damper", "0"}, {"y0_um", "-12"}, {"load_N", "0"}};
  hz_model* m = hzt_model("tests/models/bearing_static.lua", sets, 4);
  hz_options o;
  hz_options_default(&o, m);
  o.rtol = 1e-10;
  hzt_series s = hzt_run(m, &o);
  int ce = hzt_channel(m, "E");
  double e0 = hzt_at(&s, 0, ce), worst = 0, emin = e0;
  for (long i = 0; i < s.n; i++) {
    worst = fmax(worst, fabs(hzt_at(&s, i, ce) - e0));
    emin = fmin(emin, hzt_at(&s, i, ce));
  }
  CHECK(e0 > 0 && worst < 1e-4 * e0, "frozen balls, no damping: energy %.6g J drifts by %.3g", e0, worst / e0);
  printf("  --  bearing energy, balls frozen, undamped: drift %.2g over 0.3 s (%.6g J)\n", worst / e0, e0);
  hzt_series_free(&s);
  hz_model_free(m);
}

/* rig run: returns the series; channel indices looked up by name */
static hzt_series rig(const char* defect, const char* rpm, double t_end, double fs, hz_model** out) {
  hz_override sets[2] = {{"defect", defect}, {"speed_rpm", rpm}};
  hz_model* m = hzt_model("models/bearing_rig.lua", sets, 2);
  hz_options o;
  hz_options_default(&o, m);
  o.t_end = t_end;
  o.fs = fs;
  hzt_series s = hzt_run(m, &o);
  *out = m;
  return s;
}

static void test_kinematics(void) {
  const double fr = 25.0, g = 7.94 / 39.04, nb = 9, t = 1.0;
  struct { const char* defect; double f; const char* name; } k[3] = {
      {"outer", 0.5 * nb * fr * (1 - g), "BPFO"},
      {"inner", 0.5 * nb * fr * (1 + g), "BPFI"},
      {"ball", 39.04 / 7.94 * fr * (1 - g * g), "2BSF"}};
  for (int i = 0; i < 3; i++) {
    hz_model* m;
    hzt_series s = rig(k[i].defect, "1500", t, 50000, &m);
    int c = -1;
    for (int j = 0; j < m->nchan; j++) c = strcmp(m->chan_name[j], "test_on_defect") == 0 ? j : c;
    CHECK(c >= 0, "rig lacks channel test_on_defect");
    int passes = 0;
    for (long j = 1; j < s.n && c >= 0; j++) passes += hzt_at(&s, j, c) > hzt_at(&s, j - 1, c);
    double want = k[i].f * t;
    CHECK(fabs(passes - want) <= 1.0, "%s defect: %d passes in %g s, %s * t = %.2f", k[i].defect,
          passes, t, k[i].name, want);
    printf("  --  %-5s defect: %d passes in 1 s, %s * t = %.2f\n", k[i].defect, passes, k[i].name, want);
    hzt_series_free(&s);
    hz_model_free(m);
  }
}

static hz_spectrum envelope(const char* defect, const char* rpm) {
  hz_model* m;
  hzt_series s = rig(defect, rpm, 0.5, 20000, &m);
  int c = hzt_channel(m, "sensor");
  double* x = malloc((size_t)s.n * sizeof *x);
  for (long i = 0; i < s.n; i++) x[i] = hzt_at(&s, i, c);
  hz_spectrum e;
  hz_envelope_spectrum(x, s.n, 20000, 500, 8000, &e);
  free(x);
  hzt_series_free(&s);
  hz_model_free(m);
  return e;
}

static void test_envelopes(void) {
  const char* speeds[2] = {"1200", "1800"};
  const double g = 7.94 / 39.04, nb = 9;
  for (int v = 0; v < 2; v++) {
    double fr = atof(speeds[v]) / 60;
    double bpfo = 0.5 * nb * fr * (1 - g), bpfi = 0.5 * nb * fr * (1 + g);
    double bsf2 = 39.04 / 7.94 * fr * (1 - g * g), ftf = 0.5 * fr * (1 - g);
    hz_spectrum h = envelope("none", speeds[v]);
    hz_spectrum o = envelope("outer", speeds[v]);
    hz_spectrum in = envelope("inner", speeds[v]);
    hz_spectrum b = envelope("ball", speeds[v]);
    /* outer: the strongest envelope line above 5 Hz is BPFO (within a bin), far above healthy */
    int best = 0;
    for (int k = 1; k < o.nbin; k++)
      if (k * o.df > 5 && (best == 0 || o.amp[k] > o.amp[best])) best = k;
    CHECK(fabs(best * o.df - bpfo) <= o.df, "%s rpm outer: strongest envelope line %.1f Hz, BPFO %.2f",
          speeds[v], best * o.df, bpfo);
    double ro = hz_spectrum_peak(&o, bpfo, 1, NULL) / hz_spectrum_peak(&h, bpfo, 1, NULL);
    double ro2 = hz_spectrum_peak(&o, 2 * bpfo, 1, NULL) / hz_spectrum_peak(&h, 2 * bpfo, 1, NULL);
    CHECK(ro > 20 && ro2 > 10, "%s rpm outer: BPFO x%.1f, 2xBPFO x%.1f the healthy amplitude", speeds[v], ro, ro2);
    /* inner: BPFI and BPFI +- fr */
    double ri = hz_spectrum_peak(&in, bpfi, 1, NULL) / hz_spectrum_peak(&h, bpfi, 1, NULL);
    double rlo = hz_spectrum_peak(&in, bpfi - fr, 1, NULL) / hz_spectrum_peak(&h, bpfi - fr, 1, NULL);
    double rhi = hz_spectrum_peak(&in, bpfi + fr, 1, NULL) / hz_spectrum_peak(&h, bpfi + fr, 1, NULL);
    CHECK(ri > 20 && rlo > 10 && rhi > 10, "%s rpm inner: BPFI x%.1f, -fr x%.1f, +fr x%.1f healthy",
          speeds[v], ri, rlo, rhi);
    /* ball: 2 BSF with FTF sidebands */
    double rb = hz_spectrum_peak(&b, bsf2, 1, NULL) / hz_spectrum_peak(&h, bsf2, 1, NULL);
    double rbs = hz_spectrum_peak(&b, bsf2 - ftf, 1, NULL) / hz_spectrum_peak(&h, bsf2 - ftf, 1, NULL);
    CHECK(rb > 20 && rbs > 10, "%s rpm ball: 2BSF x%.1f, 2BSF-FTF x%.1f healthy", speeds[v], rb, rbs);
    printf("  --  %s rpm: outer BPFO x%.0f (strongest, %.1f Hz), inner BPFI x%.0f (+-fr x%.0f/x%.0f), "
           "ball 2BSF x%.0f (-FTF x%.0f)\n", speeds[v], ro, best * o.df, ri, rlo, rhi, rb, rbs);
    hz_spectrum_free(&h);
    hz_spectrum_free(&o);
    hz_spectrum_free(&in);
    hz_spectrum_free(&b);
  }
}

static void test_jacobian(const char* profile, const char* ecc_um, const char* wavy_um) {
  hz_override sets[3] = {{"profile", profile}, {"ecc_um", ecc_um}, {"wavy_um", wavy_um}};
  hz_model* m = hzt_model("tests/models/bearing_jac.lua", sets, 3);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  hz_initial_state(m, y);
  /* the state must have balls in and out of contact, and inside each defect */
  hz_options o;
  hz_options_default(&o, m);
  double out[5];
  hze_eval ev = {0};
  (void)ev;
  int e = 0;
  hz_channels(m, d, 0.0, y, out); /* default channels: displacements only */
  double eo[5];
  {
    double lq[5], lv[5];
    for (int a = 0; a < m->elem_locnum[e + 2]; a++) {
      lq[a] = y[m->loc_dof[m->elem_locadr[e + 2] + a]];
      lv[a] = y[m->ndof + m->loc_dof[m->elem_locadr[e + 2] + a]];
    }
    hze_eval be = {.t = 0.0, .q = lq, .v = lv};
    m->elem_type[e + 2]->outputs(m->elem_impl[e + 2], &be, eo);
  }
  CHECK(eo[2] >= 2 && eo[2] <= 7, "%s: %g balls in contact (want some in, some out)", profile, eo[2]);
  CHECK(eo[4] == 3, "%s: %g balls on a defect, want 3 (outer, inner, ball)", profile, eo[4]);
  hz_jac_report rep;
  hz_jac_check(m, d, 0.0, y, &rep);
  char rn[96], cn[96];
  CHECK(rep.worst_rel < 1e-5 && rep.missing == 0, "%s: worst %.3g at d %s / d %s, %d missing", profile,
        rep.worst_rel, hz_state_name(m, rep.worst_row, rn, 96), hz_state_name(m, rep.worst_col, cn, 96),
        rep.missing);
  printf("  --  FD Jacobian, %s defects, eccentricity %s um, waviness %s um, %g balls loaded, 3 on "
         "defects: worst rel. diff %.2g\n", profile, ecc_um, wavy_um, eo[2], rep.worst_rel);
  free(y);
  hz_data_free(d);
  hz_model_free(m);
}

static void expect_error(const char* lua, const char* want) {
  char path[] = "/tmp/hertz_bearing_XXXXXX.lua";
  int fd = mkstemps(path, 4);
  FILE* f = fdopen(fd, "w");
  fprintf(f, "local j = body{name = 'j', dofs = {'x', 'y'}, mass = 1}\n%s\n", lua);
  fclose(f);
  hz_error err = {0};
  hz_spec* s = hz_load_lua(path, NULL, 0, &err);
  hz_model* m = s ? hz_compile(s, &err) : NULL;
  CHECK(!m && strstr(err.msg, want), "want error containing \"%s\", got \"%s\"", want, err.msg);
  if (!m && strstr(err.msg, want)) printf("  --  %s\n", strstr(err.msg, "element"));
  hz_model_free(m);
  hz_spec_free(s);
  unlink(path);
}

static void test_bad_input(void) {
  const char* base = "ball_bearing{name = 'b1', inner = j, n_balls = 9, ball_diameter = 8e-3, pitch_diameter = 36e-3";
  char buf[512];
  snprintf(buf, sizeof buf, "%s, defects = {{race = 'outer', width = 0.2, depth = 1e-3}}}", base);
  expect_error(buf, "element 'b1' (ball_bearing): parameter 'defects': defect 1: width 0.2 m is not smaller than the race circumference");
  snprintf(buf, sizeof buf, "%s, clearance = -1e-6}", base);
  expect_error(buf, "element 'b1' (ball_bearing): parameter 'clearance' must be in [0, 0.001] m, got -1e-06");
  expect_error("ball_bearing{name = 'b1', inner = j, n_balls = 0, ball_diameter = 8e-3, pitch_diameter = 36e-3}",
               "element 'b1' (ball_bearing): parameter 'n_balls' must be in [1, 200]");
  expect_error("ball_bearing{name = 'b1', inner = j, n_balls = 9, ball_diameter = 40e-3, pitch_diameter = 36e-3}",
               "element 'b1' (ball_bearing): parameter 'ball_diameter': 0.04 m is not smaller than the pitch diameter 0.036 m");
  snprintf(buf, sizeof buf, "%s, defects = {{race = 'cage', width = 1e-3, depth = 1e-3}}}", base);
  expect_error(buf, "parameter 'defects'[1]: field 'race' must be one of outer|inner|ball");
  snprintf(buf, sizeof buf, "%s, defects = {{race = 'ball', ball = 12, width = 1e-3, depth = 1e-3}}}", base);
  expect_error(buf, "defect 1: ball 12, but the bearing has 9 balls");
  /* 15 balls of 8 mm need 120 mm of a 113 mm pitch circle */
  expect_error("ball_bearing{name = 'b1', inner = j, n_balls = 15, ball_diameter = 8e-3, pitch_diameter = 36e-3}",
               "element 'b1' (ball_bearing): parameter 'n_balls': 15 balls of 0.008 m do not fit on the pitch "
               "circle (0.113097 m)");
}

/* The pit's drop (physics.md 3.4): the ball's sagitta over the pit's chord, less the outer
 * raceway's own sagitta or plus the inner's when race_curvature is on.  A 6205 (7.94 mm balls
 * on 39.04 mm) with 0.6 mm pits: 11.35 um on both races without the correction; 9.435 um on the
 * outer race (-17 %) and 14.25 um on the inner (+26 %) with it. */
typedef struct drops {
  double d[4];
  int n;
} drops;
static void collect_drops(void* user, const char* elem, const char* key, const char* text,
                          double value, const char* unit) {
  drops* out = user;
  (void)value, (void)unit;
  if (strcmp(elem, "b") || strcmp(key, "defects") || !text) return;
  for (const char* p = strstr(text, "drop "); p && out->n < 4; p = strstr(p + 5, "drop "))
    out->d[out->n++] = strtod(p + 5, NULL) * 1e-6;
}

static void test_race_curvature(void) {
  const double rb = 0.5 * 7.94e-3, dm = 39.04e-3, db = 7.94e-3, hw = 0.3e-3;
  double ball = rb - sqrt(rb * rb - hw * hw);
  double ro = 0.5 * (dm + db), ri = 0.5 * (dm - db);
  double outer = ro - sqrt(ro * ro - hw * hw), inner = ri - sqrt(ri * ri - hw * hw);
  for (int curv = 0; curv < 2; curv++) {
    char path[] = "/tmp/hertz_curv_XXXXXX.lua";
    int fd = mkstemps(path, 4);
    FILE* f = fdopen(fd, "w");
    fprintf(f, "local j = body{name = 'j', dofs = {'x', 'y'}, mass = 1}\n"
               "ball_bearing{name = 'b', inner = j, n_balls = 9, ball_diameter = 7.94e-3, "
               "pitch_diameter = 39.04e-3, race_curvature = %s, defects = {\n"
               "  {race = 'outer', width = 0.6e-3, depth = 1e-3},\n"
               "  {race = 'inner', width = 0.6e-3, depth = 1e-3}}}\n",
            curv ? "true" : "false");
    fclose(f);
    hz_error err = {0};
    hz_spec* s = hz_load_lua(path, NULL, 0, &err);
    hz_model* m = s ? hz_compile(s, &err) : NULL;
    CHECK(m != NULL, "race_curvature model: %s", err.msg);
    unlink(path);
    hz_spec_free(s);
    if (!m) continue;
    double* v = calloc((size_t)m->ndof, sizeof *v);
    drops got = {{0}, 0};
    hz_model_metadata(m, v, collect_drops, &got);
    CHECK(got.n == 2, "race_curvature = %d: %d drops in the metadata", curv, got.n);
    /* the metadata prints 4 digits */
    CHECK_REL(got.d[0], curv ? ball - outer : ball, 5e-4, "outer-race pit's drop (m)");
    CHECK_REL(got.d[1], curv ? ball + inner : ball, 5e-4, "inner-race pit's drop (m)");
    printf("  --  race_curvature = %s: drops %.4g um (outer), %.4g um (inner)\n",
           curv ? "true" : "false", got.d[0] * 1e6, got.d[1] * 1e6);
    free(v);
    hz_model_free(m);
  }
}

/* The bearing's force on the outer race with the inner raceway eccentric on its shaft (physics.md
 * 15.1), at time t (shaft angle 150 t), the ring's centre at (x, y) um. */
static void ecc_force(double e_um, double ph_deg, double x_um, double y_um, double t, double f[2]) {
  char e[32], ph[32], x[32], y[32];
  snprintf(e, sizeof e, "%.17g", e_um);
  snprintf(ph, sizeof ph, "%.17g", ph_deg);
  snprintf(x, sizeof x, "%.17g", x_um);
  snprintf(y, sizeof y, "%.17g", y_um);
  hz_override sets[4] = {{"ecc_um", e}, {"ecc_phase_deg", ph}, {"x_um", x}, {"y_um", y}};
  hz_model* m = hzt_model("tests/models/bearing_ecc.lua", sets, 4);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* yv = calloc((size_t)m->nstate, sizeof *yv);
  hz_initial_state(m, yv);
  hz_channels(m, d, t, yv, f);
  free(yv);
  hz_data_free(d);
  hz_model_free(m);
}

/* An eccentric raceway is the centred one moved by e along th + phase, exactly: the force at any
 * shaft angle equals the centred bearing's with the ring displaced by that vector; and a ring at
 * rest on its eccentric raceway meets the load once per revolution. */
static void test_eccentricity(void) {
  const double e = 8.0, ph = 30.0, x = 1.0, y = -20.0;
  double worst = 0;
  for (int k = 0; k < 7; k++) {
    double t = 0.0031 * k + 0.0007, th = 150.0 * t + ph * M_PI / 180.0;
    double a[2], b[2];
    ecc_force(e, ph, x, y, t, a);
    ecc_force(0.0, 0.0, x + e * cos(th), y + e * sin(th), t, b);
    double mag = hypot(b[0], b[1]);
    worst = fmax(worst, hypot(a[0] - b[0], a[1] - b[1]) / mag);
    CHECK(mag > 100, "t = %g: the bearing carries %.3g N (want a loaded state)", t, mag);
  }
  CHECK(worst < 1e-9, "eccentric raceway vs displaced ring: worst relative difference %.3g", worst);
  /* half a revolution apart the eccentricity adds to and then takes from the ring's offset */
  double up[2], down[2];
  ecc_force(e, 0.0, 0.0, -20.0, (-M_PI / 2) / 150.0, up);  /* e along -y: 28 um */
  ecc_force(e, 0.0, 0.0, -20.0, (M_PI / 2) / 150.0, down); /* e along +y: 12 um */
  double ref28[2], ref12[2];
  ecc_force(0.0, 0.0, 0.0, -28.0, (-M_PI / 2) / 150.0, ref28); /* the balls where they are then */
  ecc_force(0.0, 0.0, 0.0, -12.0, (M_PI / 2) / 150.0, ref12);
  CHECK_REL(up[1], ref28[1], 1e-9, "eccentricity along the offset: the force of a 28 um offset (N)");
  CHECK_REL(down[1], ref12[1], 1e-9, "eccentricity against the offset: the force of a 12 um offset (N)");
  printf("  --  eccentric raceway = displaced ring within %.2g; once per revolution %.1f N <-> %.1f N\n",
         worst, -up[1], -down[1]);
}

/* The outer raceway's waviness read back through the contact law (physics.md 15.4): one ball, the
 * ring pressed 20 um towards it wherever it is, so the force is K (20 um + w(phi))^1.5 and w comes
 * back from it.  Its RMS over a turn is the one asked for, it has no order 0, 1 or above the
 * highest, and the orders' amplitudes fall as 1/l: the mean square of orders 2-3 is
 * (1/4 + 1/9) / sum_{l=2..24} 1/l^2 of the whole. */
static void test_waviness(void) {
  hz_override sets[2] = {{"wavy_um", "0.5"}, {"orders", "24"}};
  hz_model* m = hzt_model("tests/models/bearing_wavy.lua", sets, 2);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* yv = calloc((size_t)m->nstate, sizeof *yv);
  enum { N = 512 };
  double w[N], ki, ko;
  double K = hze_ball_bearing_stiffness(7.94e-3, 39.04e-3, 0, 0.52, 0.52, 206e9, 0.3, 0, &ki, &ko);
  double cage = 0.5 * (1 - 7.94 / 39.04);
  for (int j = 0; j < N; j++) {
    double phi = 2 * M_PI * j / N, f[2];
    yv[0] = 20e-6 * cos(phi);
    yv[1] = 20e-6 * sin(phi);
    hz_channels(m, d, phi / (cage * 150.0), yv, f);
    w[j] = pow(hypot(f[0], f[1]) / K, 2.0 / 3.0) - 20e-6;
  }
  double ms = 0, lo = 0, bad = 0;
  for (int l = 0; l < N / 2; l++) {
    double c = 0, s = 0;
    for (int j = 0; j < N; j++) {
      c += w[j] * cos(2 * M_PI * l * j / N);
      s += w[j] * sin(2 * M_PI * l * j / N);
    }
    double p = (l == 0 ? 1.0 : 2.0) * (c * c + s * s) / ((double)N * N); /* mean square of order l */
    ms += p;
    if (l == 2 || l == 3) lo += p;
    if (l < 2 || l > 24) bad += p;
  }
  double sum = 0;
  for (int l = 2; l <= 24; l++) sum += 1.0 / (l * l);
  CHECK_REL(sqrt(ms), 0.5e-6, 1e-3, "RMS of the outer raceway's waviness over a turn (m)");
  CHECK_REL(lo / ms, (0.25 + 1.0 / 9) / sum, 1e-3, "orders 2-3's share of the mean square (1/l amplitudes)");
  CHECK(bad < 1e-6 * ms, "orders 0, 1 and above 24 hold %.3g of the mean square", bad / ms);
  printf("  --  outer raceway waviness: RMS %.4f um, orders 2-3 %.4f of it (1/l: %.4f), outside %.1e\n",
         sqrt(ms) * 1e6, lo / ms, (0.25 + 1.0 / 9) / sum, bad / ms);
  free(yv);
  hz_data_free(d);
  hz_model_free(m);
}

/* The edge profile (physics.md 15.2) read back the same way: a 1 mm pit at 0 rad on the outer race,
 * the ball moving in +phi.  Drop D u^2, u = (x + h) / 2h from the entry edge, D the ball's sagitta
 * over the pit; at the exit edge the full D, just past it none. */
static void test_edge_profile(void) {
  hz_override sets[2] = {{"wavy_um", "0"}, {"pit_mm", "0.5"}};
  hz_model* m = hzt_model("tests/models/bearing_wavy.lua", sets, 2);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* yv = calloc((size_t)m->nstate, sizeof *yv);
  double ki, ko, K = hze_ball_bearing_stiffness(7.94e-3, 39.04e-3, 0, 0.52, 0.52, 206e9, 0.3, 0, &ki, &ko);
  double cage = 0.5 * (1 - 7.94 / 39.04), rb = 3.97e-3, W = 0.5e-3;
  double D = rb - sqrt(rb * rb - W * W / 4), h = W / (39.04e-3 + 7.94e-3);
  const double xs[] = {-1.001, -0.5, 0.0, 0.5, 0.999, 1.001};
  for (int k = 0; k < 6; k++) {
    double phi = xs[k] * h, f[2];
    yv[0] = 20e-6 * cos(phi);
    yv[1] = 20e-6 * sin(phi);
    hz_channels(m, d, phi / (cage * 150.0), yv, f);
    double drop = 20e-6 - pow(hypot(f[0], f[1]) / K, 2.0 / 3.0);
    double u = (xs[k] + 1) / 2, want = fabs(xs[k]) > 1 ? 0.0 : D * u * u;
    CHECK(fabs(drop - want) < 1e-3 * D, "edge pit at x = %+.3f h: drop %.4g um, want %.4g um", xs[k],
          drop * 1e6, want * 1e6);
  }
  printf("  --  edge profile: drop D u^2 from the entry edge to D = %.3f um at the exit, then none\n", D * 1e6);
  free(yv);
  hz_data_free(d);
  hz_model_free(m);
}

int main(void) {
  test_stiffness();
  test_statics();
  test_energy();
  test_jacobian("halfsine", "0", "0");
  test_jacobian("rect", "0", "0");
  test_jacobian("halfsine", "3", "0");
  test_jacobian("rect", "3", "0");
  test_jacobian("edge", "0", "0");
  test_jacobian("edge", "3", "0");
  test_jacobian("halfsine", "0", "0.3");
  test_jacobian("edge", "3", "0.3");
  test_eccentricity();
  test_waviness();
  test_edge_profile();
  test_bad_input();
  test_race_curvature();
  test_kinematics();
  test_envelopes();
  return hzt_finish();
}
