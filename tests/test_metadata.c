/*
 * test_metadata.c — every value an element publishes (the sidecar's metadata, `hertz freqs`,
 * Python's `meta`, and the outputs channels read), each against an independent computation: the
 * closed forms of docs/physics.md written out here, or a documented or published number — never
 * the element's own code.
 *
 * Ball bearing (physics.md 3.1, 3.3-3.5): SKF 6205 (9 balls, d = 7.94 mm, D = 39.04 mm, contact
 * angle 0), the bearing of the Case Western Reserve data: FTF = 0.3983 fr, BPFO = 3.5848 fr,
 * BPFI = 5.4152 fr, BSF = 2.3568 fr; its contact stiffness from Harris's elliptic-integral
 * solution, solved here by bisection with the complete elliptic integrals from the AGM.
 * Roller bearing (10.1-10.5): Palmgren's k1 = 8.06e10 l^(8/9), K = k1 / 2^(10/9).
 * Gear pair of models/examples/gear_pair.lua (2.1, 2.5): GMF = Z1 f_pinion, the contact ratio of
 * standard teeth, the mean mesh stiffness 4.957e8 N/m and its single-pair minimum 55.5 % of the
 * double-pair maximum (docs/elements/gear_mesh.md), Cm = 2 zeta sqrt(Km me); a planetary set's
 * mesh frequency Zs Zr / (Zs + Zr) fs (13.6).
 * ISO 281 basic dynamic ratings of the ball presets (models/lib/bearings.lua) against catalogue
 * ratings: Cr = bm fc (i cos a)^0.7 Z^(2/3) Dw^1.8 (N, mm; Dw <= 25.4 mm), bm = 1.3, fc from
 * ISO 281:2007 Table 2 (single-row radial ball bearings).  Catalogue values of the open bearings
 * in the standard-steel tables of the NSK and NTN catalogues: 6205 14.0 kN, 6207 25.7 kN (NTN
 * 25.5), 6304 15.9 kN; SKF's current catalogue rates its steel higher (14.8, 27.0, 16.8 kN: the
 * same ball sets with bm raised about 6 %).
 */
#include <unistd.h>

#include "hertz_linear.h"
#include "test_util.h"

/* ---- collecting metadata -------------------------------------------------------------------- */

typedef struct entry {
  char elem[64], key[64], text[512];
  double value;
} entry;

typedef struct metas {
  int n;
  entry e[512];
} metas;

static void collect(void* user, const char* elem, const char* key, const char* text, double value,
                    const char* unit) {
  metas* m = user;
  (void)unit;
  if (m->n >= 512) return;
  entry* e = &m->e[m->n++];
  snprintf(e->elem, sizeof e->elem, "%s", elem);
  snprintf(e->key, sizeof e->key, "%s", key);
  snprintf(e->text, sizeof e->text, "%s", text ? text : "");
  e->value = value;
}

static const entry* find(const metas* m, const char* elem, const char* key) {
  for (int i = 0; i < m->n; i++)
    if (strcmp(m->e[i].elem, elem) == 0 && strcmp(m->e[i].key, key) == 0) return &m->e[i];
  return NULL;
}

static double meta_value(const metas* m, const char* elem, const char* key) {
  const entry* e = find(m, elem, key);
  CHECK(e != NULL, "%s publishes no '%s'", elem, key);
  return e ? e->value : NAN;
}

static const char* meta_text(const metas* m, const char* elem, const char* key) {
  const entry* e = find(m, elem, key);
  CHECK(e != NULL, "%s publishes no '%s'", elem, key);
  return e ? e->text : "";
}

/* A model's metadata at its initial velocities. */
static metas metadata_of_model(hz_model* m) {
  double* y = calloc((size_t)m->nstate, sizeof *y);
  hz_initial_state(m, y);
  metas* out = calloc(1, sizeof *out);
  hz_model_metadata(m, y + m->ndof, collect, out);
  metas r = *out;
  free(out);
  free(y);
  return r;
}

static metas metadata_of(const char* rel, const hz_override* sets, int nset) {
  hz_model* m = hzt_model(rel, sets, nset);
  metas r = metadata_of_model(m);
  hz_model_free(m);
  return r;
}

/* Compile a model given as Lua text. */
static hz_model* lua_model(const char* text) {
  char path[] = "/tmp/hertz_meta_XXXXXX.lua";
  int fd = mkstemps(path, 4);
  FILE* f = fdopen(fd, "w");
  fputs(text, f);
  fclose(f);
  hz_error err = {0};
  hz_spec* s = hz_load_lua(path, NULL, 0, &err);
  hz_model* m = s ? hz_compile(s, &err) : NULL;
  hz_spec_free(s);
  unlink(path);
  if (!m) {
    fprintf(stderr, "FAIL: cannot compile the test model: %s\n", err.msg);
    exit(1);
  }
  return m;
}

/* ---- independent closed forms ------------------------------------------------------------------ */

/* Complete elliptic integrals of parameter k2 (= e of physics.md 3.1) by the AGM. */
static void elliptic(double k2, double* K, double* E) {
  double a = 1.0, b = sqrt(1.0 - k2), c2sum = 0.5 * k2, pow2 = 0.5;
  for (int i = 0; i < 40 && fabs(a - b) > 1e-16 * a; i++) {
    double an = 0.5 * (a + b), bn = sqrt(a * b), cn = 0.5 * (a - b);
    pow2 *= 2.0;
    c2sum += pow2 * cn * cn;
    a = an, b = bn;
  }
  *K = M_PI / (2.0 * a);
  *E = *K * (1.0 - c2sum);
}

/* One Hertzian point contact, K in Q = K delta^1.5 (physics.md 3.1): curvature sum and
 * difference F -> ellipticity kappa (bisection) -> delta* -> K. */
static double point_contact(double sum_rho, double F, double E, double nu) {
  double lo = 1.0 + 1e-9, hi = 100.0;
  for (int i = 0; i < 200; i++) { /* F(kappa) increases with kappa */
    double kap = 0.5 * (lo + hi), Kk, Ek;
    elliptic(1.0 - 1.0 / (kap * kap), &Kk, &Ek);
    double f = ((kap * kap + 1.0) * Ek - 2.0 * Kk) / ((kap * kap - 1.0) * Ek);
    if (f < F) lo = kap;
    else hi = kap;
  }
  double kap = 0.5 * (lo + hi), Kk, Ek;
  elliptic(1.0 - 1.0 / (kap * kap), &Kk, &Ek);
  double dstar = (2.0 * Kk / M_PI) * cbrt(M_PI / (2.0 * kap * kap * Ek));
  return 2.0 * sqrt(2.0) * E / (3.0 * (1.0 - nu * nu)) / sqrt(sum_rho) / pow(dstar, 1.5);
}

static double harris_k(double db, double dm, double f, double E, double nu) {
  double g = db / dm;
  double si = (4.0 - 1.0 / f + 2.0 * g / (1.0 - g)) / db;
  double Fi = (1.0 / f + 2.0 * g / (1.0 - g)) / (4.0 - 1.0 / f + 2.0 * g / (1.0 - g));
  double so = (4.0 - 1.0 / f - 2.0 * g / (1.0 + g)) / db;
  double Fo = (1.0 / f - 2.0 * g / (1.0 + g)) / (4.0 - 1.0 / f - 2.0 * g / (1.0 + g));
  double ki = point_contact(si, Fi, E, nu), ko = point_contact(so, Fo, E, nu);
  return pow(pow(1.0 / ki, 2.0 / 3.0) + pow(1.0 / ko, 2.0 / 3.0), -1.5);
}

/* ISO 281:2007 Table 2, fc of single-row radial ball bearings against Dw cos a / Dpw. */
static double iso281_fc(double gamma) {
  static const double g[] = {0.05, 0.06, 0.07, 0.08, 0.09, 0.10, 0.12, 0.14,
                             0.16, 0.18, 0.20, 0.22, 0.24, 0.26, 0.28, 0.30};
  static const double fc[] = {46.7, 49.1, 51.1, 52.8, 54.3, 55.5, 57.5, 58.8,
                              59.6, 59.9, 59.9, 59.6, 59.0, 58.2, 57.1, 56.0};
  for (int i = 0; i < 15; i++)
    if (gamma <= g[i + 1]) return fc[i] + (fc[i + 1] - fc[i]) * (gamma - g[i]) / (g[i + 1] - g[i]);
  return NAN;
}

/* ISO 281 basic dynamic radial rating, kN, of Z balls of Dw on the pitch diameter Dpw (mm). */
static double iso281_cr(int Z, double Dw, double Dpw) {
  return 1.3 * iso281_fc(Dw / Dpw) * pow(Z, 2.0 / 3.0) * pow(Dw, 1.8) / 1000.0;
}

/* ---- the bearings -------------------------------------------------------------------------------- */

/* the characteristic frequencies of physics.md 3.5 with a zero contact angle */
static void check_frequencies(const metas* m, const char* elem, double fr, int n, double d,
                              double D, const char* what) {
  char w[160];
  double g = d / D;
  snprintf(w, sizeof w, "%s fr (Hz)", what);
  CHECK_REL(meta_value(m, elem, "fr"), fr, 1e-12, w);
  snprintf(w, sizeof w, "%s FTF = fr/2 (1 - d/D)", what);
  CHECK_REL(meta_value(m, elem, "FTF"), 0.5 * fr * (1 - g), 1e-12, w);
  snprintf(w, sizeof w, "%s BPFO = Z fr/2 (1 - d/D)", what);
  CHECK_REL(meta_value(m, elem, "BPFO"), 0.5 * n * fr * (1 - g), 1e-12, w);
  snprintf(w, sizeof w, "%s BPFI = Z fr/2 (1 + d/D)", what);
  CHECK_REL(meta_value(m, elem, "BPFI"), 0.5 * n * fr * (1 + g), 1e-12, w);
  snprintf(w, sizeof w, "%s BSF = D fr/(2d) (1 - (d/D)^2)", what);
  CHECK_REL(meta_value(m, elem, "BSF"), D * fr / (2 * d) * (1 - g * g), 1e-12, w);
  snprintf(w, sizeof w, "%s 2BSF", what);
  CHECK_REL(meta_value(m, elem, "2BSF"), D * fr / d * (1 - g * g), 1e-12, w);
}

/* "outer width-angle W deg, drop H um, at A deg, rect" (the race's angular width 2 Wd / d_race,
 * the element's sagitta over the chord capped by the depth, physics.md 3.4, 10.3) */
static void check_defect_text(const char* text, const char* race, double wd, double depth,
                              double rel, double race_d, double angle_deg, const char* profile) {
  char r[32] = "", prof[32] = "";
  double wa = NAN, drop = NAN, at = NAN;
  int got = sscanf(text, "%31s width-angle %lf deg, drop %lf um, at %lf deg, %31s", r, &wa, &drop,
                   &at, prof);
  CHECK(got == 5, "defects text '%s' does not parse", text);
  CHECK(strcmp(r, race) == 0 && strcmp(prof, profile) == 0, "defects '%s': want %s ... %s", text,
        race, profile);
  double sag = rel - sqrt(rel * rel - 0.25 * wd * wd);
  CHECK_REL(wa, 2 * wd / race_d * 180 / M_PI, 1e-3, "defect width angle 2 Wd / d_race (deg)");
  CHECK_REL(drop, fmin(depth, sag) * 1e6, 1e-3, "defect drop: the sagitta rb - sqrt(rb^2 - Wd^2/4) (um)");
  CHECK_REL(at, angle_deg, 1e-3, "defect centre (deg)");
}

static void test_ball_bearing(void) {
  /* the rig at 1500 rpm on its 6205 preset, with slip and an outer-race pit */
  hz_override sets[] = {{"slip", "0.02"}, {"defect", "outer"}, {"defect_width_mm", "0.3"},
                        {"defect_depth_mm", "1"}};
  metas m = metadata_of("models/bearing_rig.lua", sets, 4);
  const double d = 7.94e-3, D = 39.04e-3;
  check_frequencies(&m, "bearing_test", 25.0, 9, d, D, "6205");
  CHECK_REL(meta_value(&m, "bearing_test", "BPFO") / 25.0, 3.5848, 2e-4, "6205 BPFO / fr (published)");
  CHECK_REL(meta_value(&m, "bearing_test", "BPFI") / 25.0, 5.4152, 2e-4, "6205 BPFI / fr (published)");
  CHECK_REL(meta_value(&m, "bearing_test", "FTF") / 25.0, 0.3983, 2e-4, "6205 FTF / fr (published)");
  CHECK_REL(meta_value(&m, "bearing_test", "BSF") / 25.0, 2.3568, 2e-4, "6205 BSF / fr (published)");
  double K = harris_k(d, D, 0.52, 206e9, 0.3);
  CHECK(K > 0.9e10 && K < 1.0e10, "6205 K %g outside physics.md's plausible 0.9-1.0e10", K);
  CHECK_REL(meta_value(&m, "bearing_test", "k_contact"), K, 1e-6, "6205 k_contact (Harris, N/m^1.5)");
  double mb = 7850 * M_PI * d * d * d / 6, klin = 1.5 * K * sqrt(5e-6);
  CHECK_REL(meta_value(&m, "bearing_test", "c_contact"), 2 * 0.05 * sqrt(mb * klin), 1e-6,
            "c_contact = 2 zeta sqrt(mb 1.5 K sqrt(delta0))");
  CHECK_REL(meta_value(&m, "bearing_test", "slip"), 0.02, 1e-15, "slip");
  CHECK_REL(meta_value(&m, "bearing_test", "ball_jitter"), 0.02 * 2 * M_PI / 9, 1e-12,
            "ball_jitter = slip 2 pi / Nb");
  check_defect_text(meta_text(&m, "bearing_test", "defects"), "outer", 0.3e-3, 1e-3, 0.5 * d,
                    D + d, -90, "rect");
  CHECK(strcmp(meta_text(&m, "bearing_support", "defects"), "none") == 0, "support bearing defects");
  /* the support bearing carries no slip jitter entry when slip = 0: the default rig */
  metas h = metadata_of("models/bearing_rig.lua", NULL, 0);
  CHECK(!find(&h, "bearing_test", "slip") && !find(&h, "bearing_test", "ball_jitter"),
        "no slip entries without slip");
  /* a given stiffness is published as given; the damping follows it */
  hz_model* g = lua_model(
      "local j = body{name = 'j', dofs = {'x', 'y'}, mass = 1}\n"
      "ball_bearing{name = 'b', inner = j, n_balls = 8, ball_diameter = 0.01, pitch_diameter = 0.05,"
      " stiffness = 'given', k_contact = 3e9, speed = 100, zeta = 0.1, delta0 = 4e-6, density = 7000}\n");
  metas gm = metadata_of_model(g);
  hz_model_free(g);
  CHECK_REL(meta_value(&gm, "b", "k_contact"), 3e9, 1e-15, "given k_contact");
  double mb2 = 7000 * M_PI * 1e-6 / 6;
  CHECK_REL(meta_value(&gm, "b", "c_contact"), 2 * 0.1 * sqrt(mb2 * 1.5 * 3e9 * sqrt(4e-6)), 1e-12,
            "c_contact from a given K");
  check_frequencies(&gm, "b", 100 / (2 * M_PI), 8, 0.01, 0.05, "speed-driven ball bearing");
}

static void test_roller_bearing(void) {
  hz_override sets[] = {{"bearing", "NU205"}, {"slip", "0.02"}, {"defect", "inner"},
                        {"defect_width_mm", "0.3"}, {"defect_depth_mm", "1"}};
  metas m = metadata_of("models/bearing_rig.lua", sets, 5);
  const double d = 7.5e-3, D = 39.0e-3, l = 7.7e-3;
  check_frequencies(&m, "bearing_test", 25.0, 13, d, D, "NU205");
  CHECK_REL(meta_value(&m, "bearing_test", "BPFO"), 131.25, 1e-4, "NU205 BPFO at 1500 rpm (physics.md 10.5)");
  double k1 = 8.06e10 * pow(l, 8.0 / 9.0), K = k1 / pow(2.0, 10.0 / 9.0);
  CHECK_REL(k1, 1.066e9, 1e-3, "Palmgren k1 of a 7.7 mm roller (physics.md 10.1)");
  CHECK_REL(meta_value(&m, "bearing_test", "k_race_contact"), k1, 1e-12,
            "k_race_contact = 8.06e10 l^(8/9)");
  CHECK_REL(meta_value(&m, "bearing_test", "k_contact"), K, 1e-12, "k_contact = k1 / 2^(10/9)");
  double mr = 7850 * M_PI * d * d * l / 4, klin = 10.0 / 9.0 * K * pow(5e-6, 1.0 / 9.0);
  CHECK_REL(meta_value(&m, "bearing_test", "c_contact"), 2 * 0.05 * sqrt(mr * klin), 1e-12,
            "c_contact = 2 zeta sqrt(mr (10/9) K delta0^(1/9))");
  CHECK_REL(meta_value(&m, "bearing_test", "slip"), 0.02, 1e-15, "roller slip");
  check_defect_text(meta_text(&m, "bearing_test", "defects"), "inner", 0.3e-3, 1e-3, 0.5 * d,
                    D - d, -90, "rect");
  /* given K: one race contact is 2^(10/9) K (two equal contacts in series) */
  hz_model* g = lua_model(
      "local j = body{name = 'j', dofs = {'x', 'y'}, mass = 1}\n"
      "roller_bearing{name = 'r', inner = j, n_rollers = 12, roller_diameter = 0.008,"
      " roller_length = 0.01, pitch_diameter = 0.05, stiffness = 'given', k_contact = 2e9,"
      " speed = 50, E = 103e9, nu = 0.3}\n"
      "roller_bearing{name = 'soft', inner = j, n_rollers = 12, roller_diameter = 0.008,"
      " roller_length = 0.01, pitch_diameter = 0.05, speed = 50, E = 103e9, nu = 0.3}\n");
  metas gm = metadata_of_model(g);
  hz_model_free(g);
  CHECK_REL(meta_value(&gm, "r", "k_contact"), 2e9, 1e-15, "given roller k_contact");
  CHECK_REL(meta_value(&gm, "r", "k_race_contact"), 2e9 * pow(2.0, 10.0 / 9.0), 1e-12,
            "k_race_contact = 2^(10/9) K for a given K");
  /* another material: Palmgren's law scaled by E' / E'steel (physics.md 10.1) */
  CHECK_REL(meta_value(&gm, "soft", "k_race_contact"), 8.06e10 * pow(0.01, 8.0 / 9.0) * 0.5, 1e-12,
            "k_race_contact of a half-stiff material");
}

static void test_catalogue_ratings(void) {
  /* the catalogue-true sets give the catalogue's rating; the paper's sets do not */
  CHECK_REL(iso281_cr(9, 7.94, 39.04), 14.0, 0.02, "6205 (the rig's set) ISO 281 Cr (kN)");
  CHECK_REL(iso281_cr(9, 11.1125, 53.5), 25.7, 0.02, "6207-cat ISO 281 Cr (kN)");
  CHECK_REL(iso281_cr(7, 9.525, 36.0), 15.9, 0.02, "6304-cat ISO 281 Cr (kN)");
  double p7 = iso281_cr(9, 9.2, 53.5), p4 = iso281_cr(9, 8.0, 36.0);
  CHECK(p7 < 0.75 * 25.5 && p4 < 0.92 * 15.9, "the paper's sets rate %.1f and %.1f kN", p7, p4);
  printf("  ok  the paper's 6207 and 6304 sets rate %.1f and %.1f kN (%.0f %%, %.0f %% low)\n", p7,
         p4, 100 * (1 - p7 / 25.5), 100 * (1 - p4 / 15.9));
  /* and the rig runs the sets it names: every ball preset's BPFO / fr, the roller presets as
   * roller bearings */
  struct {
    const char* name;
    int n;
    double d, D;
  } sets[] = {{"6205", 9, 7.94e-3, 39.04e-3}, {"6207", 9, 9.2e-3, 53.5e-3},
              {"6304", 9, 8.0e-3, 36e-3},     {"6207-cat", 9, 11.1125e-3, 53.5e-3},
              {"6304-cat", 7, 9.525e-3, 36e-3}, {"NU205", 13, 7.5e-3, 39.0e-3},
              {"NU206", 13, 9.0e-3, 46.5e-3}, {"NU2206", 13, 9.0e-3, 46.5e-3},
              {"NU304", 11, 9.0e-3, 36.5e-3}, {"NU207", 14, 10.0e-3, 54.0e-3}};
  for (size_t i = 0; i < sizeof sets / sizeof *sets; i++) {
    hz_override o[] = {{"bearing", sets[i].name}};
    hz_model* m = hzt_model("models/bearing_rig.lua", o, 1);
    metas mm = metadata_of_model(m);
    int roller = find(&mm, "bearing_test", "k_race_contact") != NULL;
    CHECK(roller == (sets[i].name[0] == 'N'), "bearing=%s runs a %s bearing", sets[i].name,
          roller ? "roller" : "ball");
    char w[96];
    snprintf(w, sizeof w, "bearing=%s: BPFO / fr of its set", sets[i].name);
    CHECK_REL(meta_value(&mm, "bearing_test", "BPFO") / meta_value(&mm, "bearing_test", "fr"),
              0.5 * sets[i].n * (1 - sets[i].d / sets[i].D), 1e-12, w);
    hz_model_free(m);
  }
}

/* ---- gear meshes ------------------------------------------------------------------------------- */

static void test_gear_mesh(void) {
  hz_override sets[] = {{"spall", "true"}};
  hz_model* model = hzt_model("models/examples/gear_pair.lua", sets, 1);
  metas g = metadata_of_model(model);
  const int z1 = 23, z2 = 84;
  const double m = 1.5e-3, a0 = 20 * M_PI / 180, fp = 25.0;
  CHECK_REL(meta_value(&g, "mesh", "f_pinion"), fp, 1e-12, "f_pinion (1500 rpm)");
  CHECK_REL(meta_value(&g, "mesh", "f_gear"), fp * z1 / z2, 1e-12, "f_gear = f_pinion Z1/Z2");
  CHECK_REL(meta_value(&g, "mesh", "GMF"), z1 * fp, 1e-12, "GMF = Z1 f_pinion");
  CHECK(!find(&g, "mesh", "f_carrier"), "a fixed mesh publishes no f_carrier");
  /* standard teeth (physics.md 2.1): ra = r + m, rb = r cos a0 */
  double r1 = 0.5 * m * z1, r2 = 0.5 * m * z2, ra1 = r1 + m, ra2 = r2 + m;
  double rb1 = r1 * cos(a0), rb2 = r2 * cos(a0);
  double eps = (sqrt(ra1 * ra1 - rb1 * rb1) + sqrt(ra2 * ra2 - rb2 * rb2) - (r1 + r2) * sin(a0)) /
               (M_PI * m * cos(a0));
  CHECK_REL(meta_value(&g, "mesh", "contact_ratio"), eps, 1e-12, "contact ratio of standard teeth");
  double km = meta_value(&g, "mesh", "k_mean");
  CHECK_REL(km, 4.957e8, 2e-4, "mean mesh stiffness (N/m, documented)");
  CHECK(meta_value(&g, "mesh", "k_min") == 0, "a full-width spall: the mesh carries nothing "
        "somewhere (k_min %g)", meta_value(&g, "mesh", "k_min"));
  /* the extremes are those of the stiffness table tools read (`hertz tvms`), healthy */
  hz_override healthy[] = {{"spall", "false"}};
  hz_model* hm = hzt_model("models/examples/gear_pair.lua", healthy, 1);
  hz_table t = {0};
  hz_error err = {0};
  if (hz_element_table(hm, "mesh", "mesh_stiffness", &t, &err) == 0 && t.nrow > 0) {
    int col = -1;
    for (int j = 0; j < t.ncol && col < 0; j++)
      if (strcmp(t.col_name[j], "stiffness") == 0) col = j;
    double lo = HUGE_VAL, hi = 0, sum = 0;
    for (long i = 0; col >= 0 && i < t.nrow; i++) {
      double k = t.v[i * t.ncol + col];
      lo = fmin(lo, k), hi = fmax(hi, k), sum += k;
    }
    metas hmeta = metadata_of_model(hm);
    CHECK(col >= 0, "the tvms table has a stiffness column");
    CHECK_REL(meta_value(&hmeta, "mesh", "k_min") / meta_value(&hmeta, "mesh", "k_max"), 0.555,
              2e-3, "single-pair minimum / double-pair maximum (documented)");
    CHECK_REL(meta_value(&hmeta, "mesh", "k_min"), lo, 1e-12, "k_min = the table's minimum");
    CHECK_REL(meta_value(&hmeta, "mesh", "k_max"), hi, 1e-12, "k_max = the table's maximum");
    CHECK_REL(meta_value(&hmeta, "mesh", "k_mean"), sum / t.nrow, 2e-3, "k_mean = the table's mean");
  } else {
    CHECK(0, "no tvms table: %s", err.msg);
  }
  hz_table_free(&t);
  hz_model_free(hm);
  /* damping: Cm = 2 zeta sqrt(Km me), me = Ip Ig / (Ip rbg^2 + Ig rbp^2) (the bodies' inertias) */
  double Ip = 3.8e-5, Ig = 4.8e-3, me = Ip * Ig / (Ip * rb2 * rb2 + Ig * rb1 * rb1);
  CHECK_REL(meta_value(&g, "mesh", "damping"), 2 * 0.07 * sqrt(km * me), 1e-12,
            "mesh damping 2 zeta sqrt(Km me)");
  CHECK(strcmp(meta_text(&g, "mesh", "spalls"), "pinion tooth 1: 25 x 1 x 2 mm") == 0,
        "spalls: '%s'", meta_text(&g, "mesh", "spalls"));
  hz_model_free(model);

  /* a planetary set: every mesh, sun and ring, turns with the carrier and meets at the mesh
   * frequency Zs Zr / (Zs + Zr) fs (physics.md 13.6); the carrier turns at Zs / (Zs + Zr) fs */
  metas p = metadata_of("models/planetary.lua", NULL, 0);
  const double zs = 25, zr = 95, fs = 25.0, fc = fs * zs / (zs + zr);
  const char* meshes[] = {"sun_planet1", "ring_planet1", "sun_planet2", "ring_planet3"};
  for (int k = 0; k < 4; k++) {
    char w[96];
    snprintf(w, sizeof w, "%s f_carrier = Zs/(Zs+Zr) fs", meshes[k]);
    CHECK_REL(meta_value(&p, meshes[k], "f_carrier"), fc, 1e-9, w);
    snprintf(w, sizeof w, "%s GMF = Zs Zr/(Zs+Zr) fs", meshes[k]);
    CHECK_REL(meta_value(&p, meshes[k], "GMF"), zs * zr / (zs + zr) * fs, 1e-9, w);
  }
}

/* ---- the other elements' metadata and outputs ------------------------------------------------- */

static void test_outputs(void) {
  hz_model* m = lua_model(
      "local m1 = body{name = 'm1', dofs = {'x'}, mass = 1}\n"
      "local r = body{name = 'r', dofs = {'theta'}, inertia = 1}\n"
      "local r2 = body{name = 'r2', dofs = {'theta'}, inertia = 1}\n"
      "local b = body{name = 'b', dofs = {'x', 'y'}, mass = 1}\n"
      "spring{name = 'k1', a = m1.x, k = 1e4, c = 2}\n"
      "shaft{name = 's1', a = r.theta, b = r2.theta, k = 300, c = 0.5}\n"
      "force{name = 'f1', dof = m1.x, value = 3, amplitude = 2, frequency = 5, phase = 0.3}\n"
      "force{name = 'brake', dof = r2.theta, value = 7}\n"
      "motor{name = 'drive', dof = r.theta, torque = 1, slope = 2, speed = 10}\n"
      "unbalance{name = 'u', body = b, shaft = r.theta, unbalance = 1e-4, phase = 0.2}\n"
      "lowpass{name = 'lp', input = m1.x, tau = 1e-3}\n"
      "lugre{name = 'fr', a = r.theta, Fc = 1, Fs = 1.5, vs = 0.1, sigma0 = 1e4, sigma1 = 10,"
      " sigma2 = 0.2}\n"
      "prescribed_speed{name = 'ps', dof = r2.theta, speed = 7.5}\n"
      "channel{name = 'fr_force', element = 'fr', output = 'force'}\n"
      "channel{name = 'fr_torque', element = 'fr', output = 'torque'}\n"
      "channel{name = 'fr_z', element = 'fr', output = 'z'}\n"
      "channel{name = 'ps_force', element = 'ps', output = 'force'}\n"
      "channel{name = 'ps_torque', element = 'ps', output = 'torque'}\n"
      "channel{name = 'k1_force', element = 'k1', output = 'force'}\n"
      "channel{name = 'k1_defl', element = 'k1', output = 'deflection'}\n"
      "channel{name = 's1_torque', element = 's1', output = 'torque'}\n"
      "channel{name = 's1_defl', element = 's1', output = 'deflection'}\n"
      "channel{name = 'f1_force', element = 'f1', output = 'force'}\n"
      "channel{name = 'brake_force', element = 'brake', output = 'force'}\n"
      "channel{name = 'brake_torque', element = 'brake', output = 'torque'}\n"
      "channel{name = 'drive_torque', element = 'drive', output = 'torque'}\n"
      "channel{name = 'u_fx', element = 'u', output = 'fx'}\n"
      "channel{name = 'u_fy', element = 'u', output = 'fy'}\n"
      "channel{name = 'lp_y', element = 'lp', output = 'y'}\n");
  double* y = calloc((size_t)m->nstate, sizeof *y);
  double* out = calloc((size_t)m->nchan, sizeof *out);
  /* DOFs in declaration order: m1.x, r.theta, r2.theta, b.x, b.y */
  const double x = 2e-3, xd = 0.1, th = 0.7, thd = 8.0, th2 = 0.4, thd2 = 7.5, zlp = 1.3e-3;
  double q[5] = {x, th, th2, 0, 0}, v[5] = {xd, thd, thd2, 0, 0};
  for (int i = 0; i < 5; i++) y[i] = q[i], y[m->ndof + i] = v[i];
  const double zfr = 5e-5, lam = -2.25;
  for (int e = 0; e < m->nelem; e++) {
    if (strcmp(m->elem_name[e], "lp") == 0) y[m->zadr + m->elem_zadr[e]] = zlp;
    if (strcmp(m->elem_name[e], "fr") == 0) y[m->zadr + m->elem_zadr[e]] = zfr;
    if (strcmp(m->elem_name[e], "ps") == 0) y[m->lamadr + m->elem_conadr[e]] = lam;
  }
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  const double t = 0.05;
  CHECK(d && hz_channels(m, d, t, y, out) == 0, "hz_channels: %s", err.msg);
  CHECK_REL(out[hzt_channel(m, "k1_force")], 1e4 * x + 2 * xd, 1e-12, "spring force k x + c v");
  CHECK_REL(out[hzt_channel(m, "k1_defl")], x, 1e-12, "spring deflection");
  CHECK_REL(out[hzt_channel(m, "s1_torque")], 300 * (th - th2) + 0.5 * (thd - thd2), 1e-12,
            "shaft torque k dtheta + c domega");
  CHECK_REL(out[hzt_channel(m, "s1_defl")], th - th2, 1e-12, "shaft twist");
  CHECK_REL(out[hzt_channel(m, "f1_force")], 3 + 2 * sin(2 * M_PI * 5 * t + 0.3), 1e-12,
            "force value + amplitude sin(2 pi f t + phase)");
  CHECK_REL(out[hzt_channel(m, "brake_torque")], 7, 1e-15, "a force on a rotation: torque (N*m)");
  CHECK_REL(out[hzt_channel(m, "brake_force")], 7, 1e-15, "its compatibility name 'force'");
  CHECK_REL(out[hzt_channel(m, "drive_torque")], 1 + 2 * (10 - thd), 1e-12,
            "motor torque + slope (speed - w)");
  CHECK_REL(out[hzt_channel(m, "u_fx")], 1e-4 * thd * thd * cos(th + 0.2), 1e-12,
            "unbalance fx = m e w^2 cos(theta + phase)");
  CHECK_REL(out[hzt_channel(m, "u_fy")], 1e-4 * thd * thd * sin(th + 0.2), 1e-12,
            "unbalance fy = m e w^2 sin(theta + phase)");
  CHECK_REL(out[hzt_channel(m, "lp_y")], zlp, 1e-15, "lowpass output y is its state");
  /* LuGre (physics.md 11): F = s0 z + s1 z' + s2 w, z' = w - s0 |w| z / g(w),
   * g = Fc + (Fs - Fc) exp(-(w/vs)^2) */
  double g = 1 + 0.5 * exp(-(thd / 0.1) * (thd / 0.1)), zd = thd - 1e4 * fabs(thd) * zfr / g;
  double Ffr = 1e4 * zfr + 10 * zd + 0.2 * thd;
  CHECK_REL(out[hzt_channel(m, "fr_force")], Ffr, 1e-12, "LuGre friction s0 z + s1 z' + s2 w");
  CHECK_REL(out[hzt_channel(m, "fr_torque")], Ffr, 1e-12, "LuGre on a rotation: its torque");
  CHECK_REL(out[hzt_channel(m, "fr_z")], zfr, 1e-15, "LuGre bristle state z");
  CHECK_REL(out[hzt_channel(m, "ps_force")], lam, 1e-15, "prescribed speed: the multiplier");
  CHECK_REL(out[hzt_channel(m, "ps_torque")], lam, 1e-15, "prescribed speed on a rotation: torque");
  /* units: a force on a rotation is in N*m, under either name */
  for (int e = 0; e < m->nelem; e++) {
    if (strcmp(m->elem_name[e], "brake") && strcmp(m->elem_name[e], "f1") &&
        strcmp(m->elem_name[e], "ps"))
      continue;
    int rot = strcmp(m->elem_name[e], "f1") != 0;
    for (int k = m->elem_outadr[e]; k < m->elem_outadr[e] + m->elem_outnum[e]; k++)
      CHECK(strcmp(m->out_unit[k], rot ? "N*m" : "N") == 0, "%s output %s is in %s",
            m->elem_name[e], m->out_name[k], m->out_unit[k]);
    CHECK(m->elem_outnum[e] == (rot ? 2 : 1), "%s has %d outputs", m->elem_name[e], m->elem_outnum[e]);
  }
  metas mm = metadata_of_model(m);
  CHECK_REL(meta_value(&mm, "lp", "cutoff_frequency"), 1.0 / (2 * M_PI * 1e-3), 1e-12,
            "lowpass cutoff 1 / (2 pi tau)");
  hz_data_free(d);
  free(out);
  free(y);
  hz_model_free(m);
}

int main(void) {
  test_ball_bearing();
  test_roller_bearing();
  test_catalogue_ratings();
  test_gear_mesh();
  test_outputs();
  return hzt_finish();
}
