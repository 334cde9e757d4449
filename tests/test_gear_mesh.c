/*
 * test_gear_mesh.c — the gear_mesh element against physics.md 2 and 7: contact ratio and
 * contact durations, stiffness band, fillet term, periodicity, spall dips, each compliance
 * integral against a direct beam integration along the tooth, energy with frozen stiffness, FD
 * Jacobians (in contact, at contact loss, in a spall, back flank, Lagrange term), static mesh
 * force, clear errors.
 */
#include <unistd.h>

#include "gear_mesh.h"
#include "internal.h"
#include "test_util.h"

static hz_model* mesh_model(const hz_override* sets, int n) {
  return hzt_model("tests/models/mesh_pair.lua", sets, n);
}

static int mesh_index(const hz_model* m) {
  for (int i = 0; i < m->nelem; i++)
    if (strcmp(m->elem_type[i]->name, "gear_mesh") == 0) return i;
  return -1;
}

static hzg_tvms tvms_of(const hz_model* m) {
  hzg_tvms t;
  hzg_gear_mesh_tvms(m->elem_impl[mesh_index(m)], &t);
  return t;
}

static void test_contact_ratio(void) {
  int pairs[4][2] = {{23, 84}, {20, 40}, {30, 30}, {18, 60}};
  for (int i = 0; i < 4; i++) {
    char a[16], b[16];
    snprintf(a, sizeof a, "%d", pairs[i][0]);
    snprintf(b, sizeof b, "%d", pairs[i][1]);
    hz_override sets[2] = {{"z1", a}, {"z2", b}};
    hz_model* m = mesh_model(sets, 2);
    hzg_tvms t = tvms_of(m);
    /* closed form, physics.md 2.1 */
    double mm = 1.5e-3, a0 = 20 * M_PI / 180;
    double r1 = mm * pairs[i][0] / 2, r2 = mm * pairs[i][1] / 2;
    double rb1 = r1 * cos(a0), rb2 = r2 * cos(a0), ra1 = r1 + mm, ra2 = r2 + mm;
    double eps = (sqrt(ra1 * ra1 - rb1 * rb1) + sqrt(ra2 * ra2 - rb2 * rb2) - (r1 + r2) * sin(a0)) /
                 (M_PI * mm * cos(a0));
    char what[64];
    snprintf(what, sizeof what, "%d/%d contact ratio", pairs[i][0], pairs[i][1]);
    CHECK_REL(t.contact_ratio, eps, 1e-12, what);
    /* the table itself: fraction of points with two pairs = eps - 1 */
    int two = 0, per = t.n / pairs[i][0];
    for (int k = 0; k < t.n; k++) two += t.pairs[k] == 2;
    double dbl = (double)two / t.n, sgl = 1 - dbl;
    CHECK(fabs(dbl - (eps - 1)) <= 1.5 / per && fabs(sgl - (2 - eps)) <= 1.5 / per,
          "%d/%d: double %.4f (want %.4f), single %.4f (want %.4f) mesh periods", pairs[i][0],
          pairs[i][1], dbl, eps - 1, sgl, 2 - eps);
    printf("  --  %d/%d table: double-pair %.4f, single-pair %.4f mesh periods (eps %.4f)\n",
           pairs[i][0], pairs[i][1], dbl, sgl, eps);
    hz_model_free(m);
  }
}

static void test_stiffness(void) {
  hz_model* m = mesh_model(NULL, 0);
  hzg_tvms t = tvms_of(m);
  double per_width = t.k_mean / 25e-3 / 1e9; /* N/(mm um) = 1e9 N/m^2 */
  CHECK(per_width > 17 && per_width < 21, "mean stiffness per width %.2f N/(mm um), ISO 6336 band 17-21", per_width);
  CHECK(t.k_min / t.k_max > 0.5 && t.k_min / t.k_max < 0.7, "single/double pair ratio %.3f, ~0.6", t.k_min / t.k_max);
  printf("  --  seed pair: mean Km %.4g N/m = %.2f N/(mm um); min/max %.3f\n", t.k_mean, per_width, t.k_min / t.k_max);
  /* periodic with the mesh period */
  int per = t.n / 23;
  double worst = 0;
  for (int i = 0; i + per < t.n; i++) worst = fmax(worst, fabs(t.k[i + per] - t.k[i]));
  CHECK(worst == 0, "healthy stiffness not periodic with the mesh period: %g N/m", worst);
  /* without the fillet foundation much stiffer */
  hz_override nf[1] = {{"fillet", "none"}};
  hz_model* m2 = mesh_model(nf, 1);
  hzg_tvms t2 = tvms_of(m2);
  CHECK(t2.k_mean > 1.8 * t.k_mean, "without the fillet term: %.4g vs %.4g (physics.md 2.4: ~2.5x)", t2.k_mean, t.k_mean);
  printf("  --  without fillet foundation %.2fx stiffer\n", t2.k_mean / t.k_mean);
  /* straight-line root angle: softer pinion fillet, softer mesh (~10%) */
  hz_override st[1] = {{"root_angle", "straight"}};
  hz_model* m3 = mesh_model(st, 1);
  hzg_tvms t3 = tvms_of(m3);
  CHECK(t3.k_mean < 0.97 * t.k_mean && t3.k_mean > 0.8 * t.k_mean, "straight root angle: %.4g vs %.4g", t3.k_mean, t.k_mean);
  printf("  --  straight-line root angle: mesh %.1f%% softer\n", 100 * (1 - t3.k_mean / t.k_mean));
  hz_model_free(m);
  hz_model_free(m2);
  hz_model_free(m3);
}

/* loss of stiffness against the healthy table: area, depth, length, count of separate dips */
static void spall_dip(const char* w, const char* l, double* area, double* kmin, int* len, int* dips,
                      double* pair_min) {
  hz_override sets[2] = {{"spall_width_mm", w}, {"spall_length_mm", l}};
  hz_model* h = mesh_model(NULL, 0);
  hz_model* s = mesh_model(sets, 2);
  hzg_tvms th = tvms_of(h), ts = tvms_of(s);
  *area = 0, *kmin = HUGE_VAL, *len = 0, *dips = 0, *pair_min = HUGE_VAL;
  int in = 0;
  for (int i = 0; i < ts.n; i++) {
    double loss = th.k[i] - ts.k[i];
    *area += loss;
    *kmin = fmin(*kmin, ts.k[i] / th.k[i]);
    int below = loss > 1e-3 * th.k[i];
    *len += below;
    if (below && !in) (*dips)++;
    in = below;
    for (int j = 0; j < ts.npair; j++)
      if (ts.kpair[i * ts.npair + j] < *pair_min && th.kpair[i * ts.npair + j] > 0 && th.pairs[i] == 1)
        *pair_min = ts.kpair[i * ts.npair + j];
  }
  hz_model_free(h);
  hz_model_free(s);
}

static void test_spall(void) {
  double a1, m1, a2, m2, a3, m3, p1, p2, p3;
  int l1, l2, l3, d1, d2, d3;
  spall_dip("5", "1", &a1, &m1, &l1, &d1, &p1);
  spall_dip("12", "2", &a2, &m2, &l2, &d2, &p2);
  spall_dip("25", "2", &a3, &m3, &l3, &d3, &p3);
  CHECK(d1 == 1 && d2 == 1 && d3 == 1, "one dip per revolution, got %d, %d, %d", d1, d2, d3);
  CHECK(a2 > a1 && m2 < m1 && l2 > l1, "larger spall: deeper (%.3f < %.3f) and longer (%d > %d points) dip", m2, m1, l2, l1);
  CHECK(m3 == 0 && p3 == 0, "full-width spall: the pair carries nothing (min ratio %.3g, pair %.3g N/m)", m3, p3);
  printf("  --  spall 5x1 mm: min %.3f of healthy over %d pts; 12x2 mm: %.3f over %d; 25x2 mm (full width): %.3f\n",
         m1, l1, m2, l2, m3);
  /* a spall on a gear tooth: the table spans lcm(23, 84) mesh periods and dips once */
  hz_override g[3] = {{"spall_width_mm", "10"}, {"spall_length_mm", "1"}, {"spall_member", "gear"}};
  hz_model* mg = mesh_model(g, 3);
  hzg_tvms tg = tvms_of(mg);
  CHECK(tg.n == 23 * 84 * (tg.n / (23 * 84)) && tg.n / (23 * 84) == 64, "gear spall table: %d points", tg.n);
  hz_model_free(mg);
}

/* direct beam integration along the tooth's centre line (x), physics.md 2.2-2.3 */
static void beam(const hzg_tooth* t, double a1, double E, double nu, double W, double out[3]) {
  const double rb = t->rb, a2 = t->alpha2;
  double d = rb * ((a1 + a2) * sin(a1) + cos(a1) - cos(a2));
  double h = rb * ((a1 + a2) * cos(a1) - sin(a1));
  double up = t->rf > t->rb ? a2 - sqrt(pow(t->rf / rb, 2) - 1) : a2;
#define XOF(a) (rb * (cos(a) - (a2 - (a)) * sin(a) - cos(a2)))
  double x0 = XOF(up);
  const int N = 200000;
  out[0] = out[1] = out[2] = 0;
  for (int i = 0; i <= N; i++) {
    double x = x0 + (d - x0) * i / N, lo = -a1, hi = up; /* x(alpha) decreases in alpha */
    for (int it = 0; it < 100; it++) {
      double mid = 0.5 * (lo + hi);
      if (XOF(mid) > x) lo = mid;
      else hi = mid;
    }
    double a = 0.5 * (lo + hi), hx = rb * (sin(a) + (a2 - a) * cos(a));
    double M = cos(a1) * (d - x) - h * sin(a1);
    double w = (i == 0 || i == N) ? 0.5 : 1.0, dx = (d - x0) / N;
    out[0] += w * dx * 3 * M * M / (2 * E * W * hx * hx * hx);
    out[1] += w * dx * 1.2 * (1 + nu) * cos(a1) * cos(a1) / (E * W * hx);
    out[2] += w * dx * sin(a1) * sin(a1) / (2 * E * W * hx);
  }
  if (t->rb >= t->rf) { /* straight part: constant half thickness rb sin a2, below the base circle */
    double a3 = asin(rb * sin(a2) / t->rf), L = rb * cos(a2) - t->rf * cos(a3), hb = rb * sin(a2);
    for (int i = 0; i <= N; i++) {
      double u = L * i / N, M = cos(a1) * (d + u) - h * sin(a1), w = (i == 0 || i == N) ? 0.5 : 1.0;
      out[0] += w * (L / N) * 3 * M * M / (2 * E * W * hb * hb * hb);
      out[1] += w * (L / N) * 1.2 * (1 + nu) * cos(a1) * cos(a1) / (E * W * hb);
      out[2] += w * (L / N) * sin(a1) * sin(a1) / (2 * E * W * hb);
    }
  }
#undef XOF
}

/* ring tooth: trapezoids along the centre line x, the section at each x found by bisection on the
 * involute, half-angle from the tooth/space swap: psi(r) = pi/2Z - inv a0 + inv a(r) */
static double inv_(double a) { return tan(a) - a; }
static void ring_beam(const hzg_tooth* t, double rc, double E, double nu, double W, double out[3]) {
  const double rb = t->rb, a0 = acos(rb / t->r);
#define PSI(r) (M_PI / (2.0 * t->z) - inv_(a0) + inv_(acos(rb / (r))))
  double a1 = acos(rb / rc) + PSI(rc), xc = rc * cos(PSI(rc)), hc = rc * sin(PSI(rc));
  double xr = t->rf * cos(PSI(t->rf));
  const int N = 200000;
  out[0] = out[1] = out[2] = 0;
  for (int i = 0; i <= N; i++) {
    double x = xc + (xr - xc) * i / N, lo = rc, hi = t->rf;
    for (int it = 0; it < 100; it++) {
      double mid = 0.5 * (lo + hi);
      if (mid * cos(PSI(mid)) < x) lo = mid;
      else hi = mid;
    }
    double r = 0.5 * (lo + hi), h = r * sin(PSI(r)), M = cos(a1) * (x - xc) - sin(a1) * hc;
    double w = (i == 0 || i == N) ? 0.5 : 1.0, dx = (xr - xc) / N, I = W * pow(2 * h, 3) / 12, A = 2 * h * W;
    out[0] += w * dx * M * M / (E * I);                                  /* 2U/F^2, U = M^2/2EI */
    out[1] += w * dx * 1.2 * cos(a1) * cos(a1) / (E / (2 * (1 + nu)) * A); /* G = E/2(1+nu) */
    out[2] += w * dx * sin(a1) * sin(a1) / (E * A);
  }
#undef PSI
}

static void test_ring_integrals(void) {
  const double m = 1.5e-3, a0 = 20 * M_PI / 180, E = 206e9, nu = 0.3, W = 20e-3;
  hzg_tooth t;
  memset(&t, 0, sizeof t);
  t.z = 95;
  t.r = m * 95 / 2;
  t.rb = t.r * cos(a0);
  t.ra = t.r - m;
  t.rf = t.r + 1.25 * m;
  double rcs[3] = {t.ra + 0.1e-3, t.r, t.r + 0.9e-3}; /* near the tip, at the pitch circle, near the root */
  for (int k = 0; k < 3; k++) {
    hzg_compliance c;
    hzg_ring_tooth_compliance(&t, rcs[k], E, nu, W, NULL, &c);
    double b[3];
    ring_beam(&t, rcs[k], E, nu, W, b);
    char what[96];
    snprintf(what, sizeof what, "ring Z=95, contact at r = %.2f mm: bending vs beam", rcs[k] * 1e3);
    CHECK_REL(c.bending, b[0], 1e-5, what);
    snprintf(what, sizeof what, "ring Z=95, r = %.2f mm: shear vs beam", rcs[k] * 1e3);
    CHECK_REL(c.shear, b[1], 1e-5, what);
    snprintf(what, sizeof what, "ring Z=95, r = %.2f mm: axial vs beam", rcs[k] * 1e3);
    CHECK_REL(c.axial, b[2], 1e-5, what);
  }
  /* an internal pair's table: contact ratio and double-pair share as the closed form */
  hz_model* mr = hzt_model("tests/models/ring_pair.lua", NULL, 0);
  hzg_tvms tr = tvms_of(mr);
  double rp = m * 35 / 2, rbp = rp * cos(a0), rap = rp + m, rb2 = t.rb, ra2 = t.ra, ai = m * (95 - 35) / 2;
  double eps = (sqrt(rap * rap - rbp * rbp) - sqrt(ra2 * ra2 - rb2 * rb2) + ai * sin(a0)) / (M_PI * m * cos(a0));
  CHECK_REL(tr.contact_ratio, eps, 1e-12, "35/95 internal pair: contact ratio");
  int two = 0;
  for (int k = 0; k < tr.n; k++) two += tr.pairs[k] == 2;
  CHECK(fabs((double)two / tr.n - (eps - 1)) < 1.5 / 64, "internal table: double-pair share %.4f, want %.4f",
        (double)two / tr.n, eps - 1);
  printf("  --  35/95 internal pair: contact ratio %.4f, mean stiffness %.4g N/m (%.1f N/(mm um)), min %.3g\n",
         tr.contact_ratio, tr.k_mean, tr.k_mean / 20 / 1e3 / 1e3, tr.k_min);
  /* a spall on ring tooth 1: the table spans lcm(35, 95) = 665 mesh periods, in which that tooth
   * engages 665 / 95 = 7 times, every 95 mesh periods, each time for at most eps periods */
  hz_override sw[1] = {{"spall_width_mm", "10"}};
  hz_model* ms = hzt_model("tests/models/ring_pair.lua", sw, 1);
  hzg_tvms ts = tvms_of(ms);
  int groups = 0, longest = 0, run = 0, first = -1, second = -1;
  for (int k = 0; k < ts.n; k++) {
    int low = ts.k[k] < 0.98 * tr.k[k % tr.n];
    if (low && !run) {
      groups++;
      if (first < 0) first = k;
      else if (second < 0) second = k;
    }
    run = low ? run + 1 : 0;
    if (run > longest) longest = run;
  }
  double spacing = (second - first) / 64.0, len = longest / 64.0;
  CHECK(ts.n == 64 * 665 && groups == 7 && fabs(spacing - 95) < 0.1 && len <= eps + 0.05 && ts.k_min < 0.95 * tr.k_min,
        "ring tooth spall: %d dips (want 7), %.2f mesh periods apart (95), each up to %.2f periods (eps %.2f), min %.3g",
        groups, spacing, len, eps, ts.k_min);
  printf("  --  ring tooth 1 spalled (10 x 0.5 x 1.2 mm): %d dips every %.2f mesh periods, each up to %.2f periods, "
         "min %.3g N/m (healthy %.3g)\n", groups, spacing, len, ts.k_min, tr.k_min);
  hz_model_free(ms);
  hz_model_free(mr);
}

static void test_integrals(void) {
  const double m = 1.5e-3, a0 = 20 * M_PI / 180, E = 206e9, nu = 0.3, W = 25e-3;
  int zs[2] = {23, 84};
  for (int i = 0; i < 2; i++) {
    hzg_tooth t;
    memset(&t, 0, sizeof t);
    t.z = zs[i];
    t.r = m * zs[i] / 2;
    t.rb = t.r * cos(a0);
    t.ra = t.r + m;
    t.rf = t.r - 1.25 * m;
    t.alpha2 = M_PI / (2 * zs[i]) + tan(a0) - a0;
    t.rint = 10e-3;
    /* contact near the root and near the tip of each tooth's active profile (the pinion's
     * alpha1 runs over about 0.03-0.50, the gear's over 0.27-0.40) */
    double a1s[2][2] = {{0.05, 0.3}, {0.28, 0.39}};
    for (int k = 0; k < 2; k++) {
      double a1 = a1s[i][k];
      hzg_compliance c;
      hzg_tooth_compliance(&t, a1, E, nu, W, NULL, 0, &c);
      double b[3];
      beam(&t, a1, E, nu, W, b);
      char what[96];
      snprintf(what, sizeof what, "Z=%d (%s) a1=%.2f: bending vs beam", zs[i], t.rb > t.rf ? "Rb>Rf" : "Rf>Rb", a1);
      CHECK_REL(c.bending, b[0], 1e-5, what);
      snprintf(what, sizeof what, "Z=%d a1=%.2f: shear vs beam", zs[i], a1);
      CHECK_REL(c.shear, b[1], 1e-5, what);
      snprintf(what, sizeof what, "Z=%d a1=%.2f: axial vs beam", zs[i], a1);
      CHECK_REL(c.axial, b[2], 1e-5, what);
    }
  }
}

/* Undamped, frozen stiffness: the energy 1/2 Km delta^2 + kinetic is conserved.  One-sided
 * (ccw faces only: the teeth part and fly free) to the integrator's tolerance; with both faces
 * and no free play (auto) the force turns its direction where the contact passes from one face
 * to the other, a kink each integrator step across it pays for, so somewhat less tightly. */
static void test_energy(void) {
  const char* flanks[2] = {"ccw", "auto"};
  const double tol[2] = {1e-6, 1e-5};
  for (int k = 0; k < 2; k++) {
    hz_override sets[4] = {{"constant", "true"}, {"zeta", "0"}, {"delta_um", "2"}, {"loaded_flank", flanks[k]}};
    hz_model* m = mesh_model(sets, 4);
    hz_options o;
    hz_options_default(&o, m);
    o.rtol = 1e-10;
    hzt_series s = hzt_run(m, &o);
    double e0 = hzt_at(&s, 0, 0), worst = 0, fmin_ = HUGE_VAL;
    for (long i = 0; i < s.n; i++) {
      worst = fmax(worst, fabs(hzt_at(&s, i, 0) - e0));
      fmin_ = fmin(fmin_, hzt_at(&s, i, 1));
    }
    CHECK(worst < tol[k] * e0, "undamped pair (%s), frozen stiffness: energy drift %.3g of %.4g J", flanks[k],
          worst / e0, e0);
    printf("  --  undamped pair (%s faces), frozen Km: energy drift %.2g over 0.05 s (mesh force min %.3g N)\n",
           flanks[k], worst / e0, fmin_);
    hzt_series_free(&s);
    hz_model_free(m);
  }
}

static void jac_case(const char* what, const hz_override* sets, int n) {
  hz_model* m = mesh_model(sets, n);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  hz_initial_state(m, y);
  hz_jac_report rep;
  hz_jac_check(m, d, 0.0, y, &rep);
  char rn[96], cn[96];
  CHECK(rep.worst_rel < 1e-5 && rep.missing == 0, "%s: worst %.3g at d %s / d %s, %d missing", what,
        rep.worst_rel, hz_state_name(m, rep.worst_row, rn, 96), hz_state_name(m, rep.worst_col, cn, 96), rep.missing);
  printf("  --  FD Jacobian %-34s worst rel. diff %.2g\n", what, rep.worst_rel);
  free(y);
  hz_data_free(d);
  hz_model_free(m);
}

static void test_jacobians(void) {
  hz_override in_contact[1] = {{"theta0_deg", "5.3"}};
  jac_case("in contact (double pair)", in_contact, 1);
  hz_override single[1] = {{"theta0_deg", "13.1"}};
  jac_case("in contact (single pair)", single, 1);
  hz_override loss[1] = {{"delta_um", "-0.5"}};
  jac_case("at contact loss", loss, 1);
  hz_override spall[3] = {{"spall_width_mm", "12"}, {"theta0_deg", "7.1"}, {"delta_um", "1.2"}};
  jac_case("inside the spall", spall, 3);
  hz_override back[2] = {{"backlash_um", "0.5"}, {"delta_um", "-1.3"}};
  jac_case("back flank (backlash)", back, 2);
  hz_override lag[2] = {{"lagrange", "true"}, {"theta0_deg", "9.3"}};
  jac_case("with the Lagrangian term", lag, 2);
}

static void test_static_force(void) {
  hz_model* m = hzt_model("models/examples/gear_pair.lua", NULL, 0);
  hz_options o;
  hz_options_default(&o, m);
  o.t_end = 0.2;
  hzt_series s = hzt_run(m, &o);
  int c = hzt_channel(m, "mesh_force");
  double mean = 0;
  for (long i = 0; i < s.n; i++) mean += hzt_at(&s, i, c);
  mean /= s.n;
  double rbg = 0.5 * 1.5e-3 * 84 * cos(20 * M_PI / 180);
  CHECK_REL(mean, 20.0 / rbg, 0.01, "mean mesh force under 20 N*m = T2/Rbg (N)");
  hzt_series_free(&s);
  hz_model_free(m);
}

/* stiffness and loaded flank at the initial state of mesh_pair with these settings */
static void state_k_in(const char* file, const hz_override* sets, int n, double* k, double* flank) {
  hz_model* m = hzt_model(file, sets, n);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  double* out = calloc((size_t)m->nchan, sizeof *out);
  hz_initial_state(m, y);
  hz_channels(m, d, 0.0, y, out);
  *k = out[hzt_channel(m, "k")];
  *flank = out[hzt_channel(m, "flank")];
  free(y);
  free(out);
  hz_data_free(d);
  hz_model_free(m);
}

static void state_k(const hz_override* sets, int n, double* k, double* flank) {
  state_k_in("tests/models/mesh_pair.lua", sets, n, k, flank);
}

/* The cw faces are the mirror image of the ccw faces about the centre line (physics.md 13.1).
 * Independently of the element's phase constant: pinion tooth 1's ccw face passes the pitch point
 * when the face, half a tooth thickness (pi/2Z) from the tooth's centre line, points along +X, at
 * theta_pitch = (sqrt(Ra2^2 - Rb2^2) - Rb2 tan a0) / Rbp after entry; so the tooth's centre line is
 * at phi0 = -theta_pitch - pi/(2 Z1) when it enters, and the mirror maps pinion angle th to
 * -th - 2 phi0.  A spall on tooth 1's cw face must then show where the ccw one did. */
static void cw_mirror(const char* member, const char* cw_tooth) {
  const double a0 = 20 * M_PI / 180, mm_ = 1.5e-3, z1 = 23, z2 = 84;
  const double rbp = 0.5 * mm_ * z1 * cos(a0), rbg = 0.5 * mm_ * z2 * cos(a0), ra2 = 0.5 * mm_ * z2 + mm_;
  const double th_pitch = (sqrt(ra2 * ra2 - rbg * rbg) - rbg * tan(a0)) / rbp;
  const double phi0 = -th_pitch - M_PI / (2 * z1);
  const double deg_ = 180 / M_PI;
  double worst = 0, kmin = HUGE_VAL, kmax = 0;
  int wrong_flank = 0;
  for (int i = 0; i < 12; i++) {
    double th = (1.3 + 2.1 * i) / deg_; /* across tooth 1's spalled engagement */
    /* ccw contact: 0.05 um; the pinion's angle is th0 + delta / rbp (x0 = 0) */
    double pin_ccw = th + 0.05e-6 / rbp, pin_cw = -pin_ccw - 2 * phi0;
    double th0_cw = pin_cw - (-0.55e-6) / rbp; /* backlash 0.5 um: 0.05 um into the cw faces */
    char a[40], b[40];
    snprintf(a, sizeof a, "%.17g", th * deg_);
    snprintf(b, sizeof b, "%.17g", th0_cw * deg_);
    hz_override ccw[8] = {{"theta0_deg", a}, {"delta_um", "0.05"}, {"x0_um", "0"}, {"backlash_um", "0.5"},
                          {"spall_width_mm", "12"}, {"spall_flank", "ccw"}, {"zeta", "0"}, {"spall_member", member}};
    hz_override cw[9] = {{"theta0_deg", b}, {"delta_um", "-0.55"}, {"x0_um", "0"}, {"backlash_um", "0.5"},
                         {"spall_width_mm", "12"}, {"spall_flank", "cw"}, {"zeta", "0"}, {"spall_member", member},
                         {"spall_tooth", cw_tooth}};
    double k1, f1, k2, f2;
    state_k(ccw, 8, &k1, &f1);
    state_k(cw, 9, &k2, &f2);
    wrong_flank += f1 != 1 || f2 != -1;
    worst = fmax(worst, fabs(k2 / k1 - 1));
    kmin = fmin(kmin, k1);
    kmax = fmax(kmax, k1);
  }
  CHECK(!wrong_flank, "%d states touched the wrong flank", wrong_flank);
  CHECK(worst < 1e-6 && kmin < 0.8 * kmax, "cw faces at the mirrored angle, %s spall: stiffness differs by %.3g "
        "(ccw %.4g..%.4g N/m)", member, worst, kmin, kmax);
  printf("  --  cw faces at the mirror angle of the ccw faces, spall on %s tooth %s (cw) / 1 (ccw): stiffness equal "
         "to %.1e over 12 angles (%.3g..%.3g N/m)\n", member, cw_tooth, worst, kmin, kmax);
}

/* the same for an internal pair (a planet in a ring): entry where the ring's tip circle cuts the
 * line of action, th_pitch = tan a0 - (sqrt(ra2^2 - Rb2^2) - a sin a0) / Rbp (physics.md 13.4) */
static void ring_mirror(const char* member, const char* cw_tooth) {
  const double a0 = 20 * M_PI / 180, mm_ = 1.5e-3, z1 = 35, z2 = 95, deg_ = 180 / M_PI;
  const double rbp = 0.5 * mm_ * z1 * cos(a0), rbg = 0.5 * mm_ * z2 * cos(a0), ra2 = 0.5 * mm_ * z2 - mm_;
  const double ai = 0.5 * mm_ * (z2 - z1);
  const double th_pitch = tan(a0) - (sqrt(ra2 * ra2 - rbg * rbg) - ai * sin(a0)) / rbp;
  const double phi0 = -th_pitch - M_PI / (2 * z1);
  double worst = 0, kmin = HUGE_VAL, kmax = 0;
  int wrong = 0;
  for (int i = 0; i < 10; i++) {
    double th = (0.7 + 1.9 * i) / deg_;
    /* the ring follows at th z1/z2 (same sense); the planet's windup delta/rbp */
    double pin_ccw = th + 0.05e-6 / rbp, pin_cw = -pin_ccw - 2 * phi0;
    double th0_cw = pin_cw + 0.55e-6 / rbp;
    char a[40], b[40];
    snprintf(a, sizeof a, "%.17g", th * deg_);
    snprintf(b, sizeof b, "%.17g", th0_cw * deg_);
    /* the ring's angle must be the mirror too: theta0 z1/z2 gives -(...) for the mirrored theta0 */
    hz_override ccw[6] = {{"theta0_deg", a}, {"delta_um", "0.05"}, {"backlash_um", "0.5"},
                          {"spall_width_mm", "10"}, {"spall_flank", "ccw"}, {"spall_member", member}};
    hz_override cw[7] = {{"theta0_deg", b}, {"delta_um", "-0.55"}, {"backlash_um", "0.5"},
                         {"spall_width_mm", "10"}, {"spall_flank", "cw"}, {"spall_member", member},
                         {"spall_tooth", cw_tooth}};
    double k1, f1, k2, f2;
    state_k_in("tests/models/ring_pair.lua", ccw, 6, &k1, &f1);
    state_k_in("tests/models/ring_pair.lua", cw, 7, &k2, &f2);
    wrong += f1 != 1 || f2 != -1;
    worst = fmax(worst, fabs(k2 / k1 - 1));
    kmin = fmin(kmin, k1);
    kmax = fmax(kmax, k1);
  }
  CHECK(!wrong && worst < 1e-6 && kmin < 0.8 * kmax, "internal pair, cw faces at the mirrored angle, %s spall: "
        "%d wrong flanks, stiffness differs by %.3g (ccw %.4g..%.4g N/m)", member, wrong, worst, kmin, kmax);
  printf("  --  internal pair: cw faces at the mirror angle, spall on %s tooth %s (cw) / 1 (ccw): stiffness equal "
         "to %.1e over 10 angles (%.3g..%.3g N/m)\n", member, cw_tooth, worst, kmin, kmax);
}

/* the pinion tooth maps to itself; on the gear, the tooth behind (the next into mesh) faces the
 * pinion tooth's cw face: gear tooth 1's ccw face mirrors onto gear tooth 2's cw face */
static void test_cw_mirror(void) {
  cw_mirror("pinion", "1");
  cw_mirror("gear", "2");
  ring_mirror("pinion", "1");
  ring_mirror("gear", "2");
}

static void expect_error(const hz_override* sets, int n, const char* want) {
  hz_error err = {0};
  hz_spec* s = hz_load_lua(hzt_path("tests/models/mesh_pair.lua"), sets, n, &err);
  hz_model* m = s ? hz_compile(s, &err) : NULL;
  CHECK(!m && strstr(err.msg, want), "want \"%s\", got \"%s\"", want, err.msg);
  if (!m && strstr(err.msg, want)) printf("  --  %s\n", strstr(err.msg, "element"));
  hz_model_free(m);
  hz_spec_free(s);
}

static void test_bad_input(void) {
  hz_override under[1] = {{"z1", "12"}};
  expect_error(under, 1, "parameter 'z_pinion': 12 teeth are below the undercut limit 17.1");
  hz_override eps[3] = {{"addendum", "0.5"}, {"z1", "20"}, {"z2", "40"}};
  expect_error(eps, 3, "contact ratio 0.");
  hz_override big[2] = {{"spall_width_mm", "10"}, {"spall_length_mm", "8"}};
  expect_error(big, 2, "the spall is larger than the tooth");
  hz_override deep[2] = {{"spall_width_mm", "10"}, {"spall_depth_mm", "5"}};
  expect_error(deep, 2, "is not less than the tooth thickness");
  hz_override bore[1] = {{"bore_pinion_mm", "16"}};
  expect_error(bore, 1, "parameter 'bore_pinion': bore radius 0.016 m is not inside the root radius");
}

int main(void) {
  test_contact_ratio();
  test_stiffness();
  test_spall();
  test_integrals();
  test_ring_integrals();
  test_energy();
  test_jacobians();
  test_static_force();
  test_cw_mirror();
  test_bad_input();
  return hzt_finish();
}
