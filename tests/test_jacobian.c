/*
 * test_jacobian.c — every element's analytic Jacobian against central finite differences of its
 * own forces (physics.md 7), through the engine's checker; and the checker itself fails on an
 * element whose Jacobian is wrong.
 */
#include "internal.h"
#include "test_util.h"

static void check_model(const char* file, double tol) {
  hz_model* m = hzt_model(file, NULL, 0);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  hz_initial_state(m, y);
  CHECK(hz_consistent_multipliers(m, d, 0.0, y, &err) == 0, "%s: multipliers: %s", file, err.msg);
  hz_jac_report rep;
  CHECK(hz_jac_check(m, d, 0.0, y, &rep) == 0, "%s: check failed to evaluate", file);
  char rn[96], cn[96];
  CHECK(rep.worst_rel < tol, "%s: worst relative difference %.3g at d %s / d %s", file,
        rep.worst_rel, hz_state_name(m, rep.worst_row, rn, 96), hz_state_name(m, rep.worst_col, cn, 96));
  CHECK(rep.missing == 0, "%s: %d entries outside the pattern", file, rep.missing);
  printf("  --  %-40s worst rel. diff %.2g, nnz %d\n", file, rep.worst_rel, m->nnz);
  free(y);
  hz_data_free(d);
  hz_model_free(m);
}

/* A spring whose Jacobian forgets the damping: the checker must catch it. */
typedef struct bad_spring {
  int a;
  double k, c;
} bad_spring;
static const hze_param bad_params[] = {
    {"a", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "DOF", NULL, 0},
};
static int bad_declare(hze_build* b, void** impl) {
  bad_spring* s = calloc(1, sizeof *s);
  s->a = hze_bind_dof(b, 0, NULL, HZE_FORCED);
  s->k = 1e4;
  s->c = 50;
  *impl = s;
  return s->a < 0;
}
static void bad_forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const bad_spring* s = impl;
  f[s->a] -= s->k * ev->q[s->a] + s->c * ev->v[s->a];
}
static void bad_jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  (void)ev;
  const bad_spring* s = impl;
  jac->dfdq[0] -= s->k; /* d/dv forgotten */
}
static const hze_type bad_type = {.abi_version = HZE_ABI_VERSION, .name = "bad_spring", .doc = "test",
                                  .params = bad_params, .nparam = 1, .declare = bad_declare,
                                  .destroy = free, .forces = bad_forces, .jacobian = bad_jacobian};

/* A body of 1 kg with one DOF x, and an element of type ty on it: the model. */
static hz_model* one_body_with(const hze_type* ty, const char* name) {
  hz_spec* s = hz_spec_new(name, "");
  hz_error err = {0};
  hz_spec_elem* body = hz_spec_add_element(s, hz_find_type("body"), "m", "test:1");
  body->val[0].num = 1.0, body->val[0].set = 1; /* mass */
  body->val[2].strs = calloc(1, sizeof(char*));
  body->val[2].strs[0] = strdup("x");
  body->val[2].n = 1, body->val[2].set = 1;
  hz_spec_elem* e = hz_spec_add_element(s, ty, name, "test:2");
  e->val[0].str = strdup("m.x"), e->val[0].set = 1;
  hz_model* m = hz_compile(s, &err);
  CHECK(m != NULL, "compile %s: %s", name, err.msg);
  hz_spec_free(s);
  return m;
}

static void checker_catches_a_wrong_jacobian(void) {
  hz_error err = {0};
  hz_model* m = one_body_with(&bad_type, "wrong");
  if (!m) return;
  hz_data* d = hz_data_new(m, &err);
  double y[2] = {1e-3, 0.1};
  hz_jac_report rep;
  hz_jac_check(m, d, 0.0, y, &rep);
  char rn[96], cn[96];
  CHECK(rep.worst_rel > 0.5 && rep.worst_row == 1 && rep.worst_col == 1,
        "wrong Jacobian not caught: worst %.3g at d %s / d %s", rep.worst_rel,
        hz_state_name(m, rep.worst_row, rn, 96), hz_state_name(m, rep.worst_col, cn, 96));
  printf("  --  checker flags a forgotten damping term: rel. diff %.2g at d %s / d %s\n",
         rep.worst_rel, hz_state_name(m, rep.worst_row, rn, 96), hz_state_name(m, rep.worst_col, cn, 96));
  hz_data_free(d);
  hz_model_free(m);
}

/* A body between two Hertzian contacts with ground, one on each side and both just touching:
 * f = -K sign(q) |q|^1.5.  At q = 0 its derivative is 0, which central and one-sided differences
 * alike reach only like h^0.5 (about -K sqrt(h) = -1e5 at the check's step):
 * the checker must accept the right entry by extrapolating, name the kink with its order, and
 * still refuse an entry that is wrong, even by a small part of those differences. */
static double kink_error; /* added to the analytic entry: 0 is right */
typedef struct kink {
  int a;
} kink;
static int kink_declare(hze_build* b, void** impl) {
  kink* s = calloc(1, sizeof *s);
  s->a = hze_bind_dof(b, 0, NULL, HZE_FORCED);
  *impl = s;
  return s->a < 0;
}
static void kink_forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const kink* s = impl;
  double q = ev->q[s->a];
  f[s->a] -= 1e10 * q * sqrt(fabs(q));
}
static void kink_jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const kink* s = impl;
  double q = ev->q[s->a];
  jac->dfdq[0] -= 1.5e10 * sqrt(fabs(q)) + kink_error;
}
static const hze_type kink_type = {.abi_version = HZE_ABI_VERSION, .name = "kink", .doc = "test",
                                   .params = bad_params, .nparam = 1, .declare = kink_declare,
                                   .destroy = free, .forces = kink_forces, .jacobian = kink_jacobian};

static void checker_at_a_kink(void) {
  hz_error err = {0};
  hz_model* m = one_body_with(&kink_type, "contact");
  if (!m) return;
  hz_data* d = hz_data_new(m, &err);
  double y[2] = {0.0, 0.0};
  hz_jac_report rep;
  kink_error = 0.0;
  hz_jac_check(m, d, 0.0, y, &rep);
  CHECK(rep.worst_rel < 1e-8 && rep.slow == 1 && rep.slow_row == 1 && rep.slow_col == 0 &&
            fabs(rep.slow_order - 0.5) < 1e-3,
        "kink, right entry: worst %.3g, %d kinks (want 1 at d v / d q), order %.4f (want 0.5)",
        rep.worst_rel, rep.slow, rep.slow_order);
  printf("  --  contact at its edge: accepted as a kink of order h^%.4f, extrapolated rel. diff %.2g\n",
         rep.slow_order, rep.worst_rel);
  for (int k = 0; k < 2; k++) { /* wrong by 1e3 and by 10 N/m, the differences being ~1e5 */
    kink_error = k ? 10.0 : 1e3;
    hz_jac_check(m, d, 0.0, y, &rep);
    CHECK(rep.worst_rel > 1e-4 && rep.slow == 0 && rep.worst_row == 1 && rep.worst_col == 0,
          "kink, entry wrong by %g: worst %.3g, %d kinks (want a failure, no kink)", kink_error,
          rep.worst_rel, rep.slow);
    printf("  --  contact at its edge, entry wrong by %g: rel. diff %.2g\n", kink_error, rep.worst_rel);
  }
  hz_data_free(d);
  hz_model_free(m);
}

/* A linear contact exactly at its edge, as an unloaded gear mesh is: f = -k q for q > 0 (one
 * flank), -k2 q for q < 0 (the other flank, k2 = 0: none), its analytic entry the open contacts'
 * 0 plus lin_error.  The slope jumps at q = 0, no central difference comes near either side, and
 * the checker must accept 0 or a side's slope there, and still refuse a value that is neither
 * (nor the two sides' mean, which central differences give): a side's slope off by 1 %, twice
 * it, a value between the sides.  With both flanks (k2 > 0, no backlash) no difference gives the
 * open contacts' 0: that is the slope jump, counted as a one-sided kink. */
static double lin_error, lin_k2;
static void lin_forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const kink* s = impl;
  double q = ev->q[s->a];
  f[s->a] -= q > 0 ? 1e8 * q : lin_k2 * q;
}
static void lin_jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const kink* s = impl;
  double q = ev->q[s->a];
  jac->dfdq[0] -= (q > 0 ? 1e8 : q < 0 ? lin_k2 : 0.0) + lin_error;
}
static const hze_type lin_type = {.abi_version = HZE_ABI_VERSION, .name = "lin_contact",
                                  .doc = "test", .params = bad_params, .nparam = 1,
                                  .declare = kink_declare, .destroy = free, .forces = lin_forces,
                                  .jacobian = lin_jacobian};

static void checker_at_a_slope_jump(void) {
  hz_error err = {0};
  hz_model* m = one_body_with(&lin_type, "unloaded_mesh");
  if (!m) return;
  hz_data* d = hz_data_new(m, &err);
  double y[2] = {0.0, 0.0};
  hz_jac_report rep;
  const double right[3][2] = {{0, 0}, {0, 3e7}, {1e8, 3e7}}; /* {lin_error, k2} */
  for (int k = 0; k < 3; k++) {
    lin_error = right[k][0], lin_k2 = right[k][1];
    hz_jac_check(m, d, 0.0, y, &rep);
    int jump = k == 1; /* the others match a one-sided difference at h */
    CHECK(rep.worst_rel < 1e-8 && rep.slow == jump && rep.one_sided == jump &&
              (!jump || (rep.slow_row == 1 && rep.slow_col == 0 && rep.slow_order == 1.0)),
          "slope jump (k2 %g), analytic %g: worst %.3g, %d kinks, %d one-sided (want 1)", lin_k2,
          lin_error, rep.worst_rel, rep.slow, rep.one_sided);
    printf("  --  linear contact at its edge (k2 = %g), analytic %g: accepted (%d one-sided kink), "
           "rel. diff %.2g\n", lin_k2, lin_error, rep.one_sided, rep.worst_rel);
  }
  const double wrong[3][2] = {{1.01e8, 0}, {2e8, 3e7}, {1.5e7, 3e7}};
  for (int k = 0; k < 3; k++) {
    lin_error = wrong[k][0], lin_k2 = wrong[k][1];
    hz_jac_check(m, d, 0.0, y, &rep);
    CHECK(rep.worst_rel > 1e-3 && rep.slow == 0 && rep.one_sided == 0 && rep.worst_row == 1,
          "slope jump (k2 %g), analytic %g wrong: worst %.3g, %d kinks (want a failure)", lin_k2,
          lin_error, rep.worst_rel, rep.slow);
    printf("  --  linear contact at its edge (k2 = %g), analytic %g: refused, rel. diff %.2g\n",
           lin_k2, lin_error, rep.worst_rel);
  }
  hz_data_free(d);
  hz_model_free(m);
}

/* An element whose force reads, through a buffer shared between instances, the DOF of the
 * instance evaluated before it: a coupling its declaration does not show (d f_k / d q_{k-1}). */
static double leak_q[1024];
typedef struct leaky {
  int a, k;
} leaky;
static const hze_param leaky_params[] = {
    {"a", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "DOF", NULL, 0},
};
static int nleaky;
static int leaky_declare(hze_build* b, void** impl) {
  leaky* s = calloc(1, sizeof *s);
  s->a = hze_bind_dof(b, 0, NULL, HZE_FORCED);
  s->k = nleaky++ % 1024;
  *impl = s;
  return s->a < 0;
}
static void leaky_forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const leaky* s = impl;
  leak_q[s->k] = ev->q[s->a];
  f[s->a] -= 1e4 * (ev->q[s->a] - (s->k ? leak_q[s->k - 1] : 0.0));
}
static void leaky_jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  (void)impl, (void)ev;
  jac->dfdq[0] -= 1e4;
}
static const hze_type leaky_type = {.abi_version = HZE_ABI_VERSION, .name = "leaky", .doc = "test",
                                    .params = leaky_params, .nparam = 1, .declare = leaky_declare,
                                    .destroy = free, .forces = leaky_forces, .jacobian = leaky_jacobian};

/* n bodies, each with a leaky element (and a spring to ground) */
static hz_model* leaky_chain(int n) {
  hz_spec* s = hz_spec_new("leaky_chain", "");
  hz_error err = {0};
  char name[32], dof[40];
  for (int i = 0; i < n; i++) {
    snprintf(name, sizeof name, "m%d", i);
    hz_spec_elem* body = hz_spec_add_element(s, hz_find_type("body"), name, "test:1");
    body->val[0].num = 1.0, body->val[0].set = 1; /* mass */
    body->val[2].strs = calloc(1, sizeof(char*));
    body->val[2].strs[0] = strdup("x");
    body->val[2].n = 1, body->val[2].set = 1;
    snprintf(name, sizeof name, "k%d", i);
    snprintf(dof, sizeof dof, "m%d.x", i);
    hz_spec_elem* k = hz_spec_add_element(s, hz_find_type("spring"), name, "test:2");
    k->val[0].str = strdup(dof), k->val[0].set = 1; /* a; b: ground */
    k->val[2].num = 1e3, k->val[2].set = 1;         /* k */
  }
  nleaky = 0;
  for (int i = 0; i < n; i++) {
    snprintf(name, sizeof name, "leak%d", i);
    hz_spec_elem* e = hz_spec_add_element(s, &leaky_type, name, "test:3");
    snprintf(dof, sizeof dof, "m%d.x", i);
    e->val[0].str = strdup(dof), e->val[0].set = 1;
  }
  hz_model* m = hz_compile(s, &err);
  CHECK(m != NULL, "compile leaky chain: %s", err.msg);
  hz_spec_free(s);
  return m;
}

/* The coloured check: a few groups whatever the size, the same verdict as column by column. */
static void coloured_check(void) {
  hz_override big = {"bodies", "20000"};
  hz_model* m = hzt_model("bench/models/spring_chain.lua", &big, 1);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  for (int i = 0; i < m->nstate; i++) y[i] = 1e-4 * sin(0.37 * i);
  hz_jac_report rep;
  CHECK(hz_jac_check(m, d, 0.0, y, &rep) == 0, "spring chain: check failed to evaluate");
  /* a chain couples each DOF to its two neighbours: q columns need 3 groups, v columns 3 more */
  CHECK(rep.groups <= 6, "20,000-body chain: %d column groups (want <= 6)", rep.groups);
  CHECK(rep.worst_rel < 1e-6 && rep.missing == 0, "spring chain: worst %.3g, %d missing",
        rep.worst_rel, rep.missing);
  printf("  --  20,000-body chain: %d column groups for %d states, worst rel. diff %.2g\n",
         rep.groups, m->nstate, rep.worst_rel);
  free(y);
  hz_data_free(d);
  hz_model_free(m);

  /* two bodies: the undeclared entry is named exactly */
  m = leaky_chain(2);
  if (!m) return;
  d = hz_data_new(m, &err);
  double y2[4] = {1e-3, -2e-3, 0, 0};
  char rn[96], cn[96];
  hz_jac_check(m, d, 0.0, y2, &rep);
  CHECK(rep.missing == 1 && rep.missing_row == 3 && rep.missing_col == 0 &&
            fabs(rep.missing_value - 1e4) < 1e-2,
        "leaky pair: %d missing, first d %s / d %s = %.6g (want 1 at d v[m1.x] / d q[m0.x] = 1e4)",
        rep.missing, hz_state_name(m, rep.missing_row, rn, 96), hz_state_name(m, rep.missing_col, cn, 96),
        rep.missing_value);
  hz_data_free(d);
  hz_model_free(m);

  /* a long leaky chain: the grouped columns hide each undeclared entry behind the declared one of
   * its row; the re-probe must still count every one of them */
  m = leaky_chain(500);
  if (!m) return;
  d = hz_data_new(m, &err);
  y = calloc((size_t)m->nstate, sizeof *y);
  for (int i = 0; i < m->nstate; i++) y[i] = 1e-4 * cos(0.11 * i);
  hz_jac_check(m, d, 0.0, y, &rep);
  CHECK(rep.groups < 10 && rep.missing == 499,
        "leaky chain: %d groups, %d missing (want 499), worst %.3g", rep.groups, rep.missing,
        rep.worst_rel);
  free(y);
  hz_data_free(d);
  hz_model_free(m);
}

int main(void) {
  check_model("tests/models/all_elements.lua", 1e-6);
  check_model("tests/models/drive_ida.lua", 1e-6); /* the constraint element, residual form */
  check_model("models/examples/two_mass.lua", 1e-6);
  check_model("tests/models/roller_planet.lua", 1e-5); /* a roller planet bearing: both races turn */
  check_model("tests/models/realism_elements.lua", 1e-5); /* slip, unbalance, misalignment, ripple, sensor */
  checker_catches_a_wrong_jacobian();
  checker_at_a_kink();
  checker_at_a_slope_jump();
  coloured_check();
  return hzt_finish();
}
