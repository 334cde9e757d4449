/*
 * test_linear_budget.c — the work bound and the cancel check of the linear analyses
 * (hertz_linear.h): a dense eigen-solve above HERTZ_MAX_LINEAR_GFLOP is refused before it starts
 * with the message naming the variable; raising the variable lets it run; an FRF is bounded by
 * its first factorisation times its frequencies; the calling thread's cancel check stops the
 * FRF between frequencies and the linearisation between samples.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hertz.h"
#include "hertz_linear.h"
#include "test_util.h"

static hz_model* chain(int n) {
  char v[32];
  snprintf(v, sizeof v, "%d", n);
  hz_override s = {"bodies", v};
  return hzt_model("bench/models/spring_chain.lua", &s, 1);
}

/* the linearisation at the initial state (no static solve: the chain is at rest) */
static int linearize(const hz_model* m, hz_data* d, hz_linearization* lin, hz_error* err) {
  hz_point_options po = {.samples = 1, .frozen = 1};
  double* y = calloc((size_t)m->nstate, sizeof *y);
  int rc = hz_linearize(m, d, y, &po, lin, err);
  free(y);
  return rc;
}

static int polls, cancel_after;
static int count_polls(void* user) {
  (void)user;
  return ++polls > cancel_after;
}

int main(void) {
  hz_error err = {0};
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  hz_modes_result r;
  hz_linearization lin;

  /* 1. a 2000-DOF damped chain: 200 n^3 = 1.6e12 flops, refused at the default 300 GFLOP */
  unsetenv("HERTZ_MAX_LINEAR_GFLOP");
  hz_model* m = chain(2000);
  hz_data* d = hz_data_new(m, &err);
  CHECK(linearize(m, d, &lin, &err) == 0, "linearise 2000: %s", err.msg);
  err = (hz_error){0};
  int rc = hz_modes_of(m, &lin, &mo, &r, &err);
  const char* want =
      "modes: the damped state-space eigenproblem of 2000 DOFs costs about 1.6e+03 GFLOP, above "
      "the limit of 300 GFLOP (raise it with HERTZ_MAX_LINEAR_GFLOP)";
  CHECK(rc == HZ_ERR_INPUT && strcmp(err.msg, want) == 0, "2000 DOFs: rc %d '%s'", rc, err.msg);
  if (rc == HZ_ERR_INPUT) printf("  ok  refused: %s\n", err.msg);
  hz_linearization_free(&lin);
  hz_data_free(d);
  hz_model_free(m);

  /* 2. 100 DOFs: 200e6 flops; refused under a budget of 0.1 GFLOP is not expressible (whole
   * GFLOPs), so 300 DOFs (5.4 GFLOP): refused at 5, solved at 6 with 300 modes */
  m = chain(300);
  d = hz_data_new(m, &err);
  CHECK(linearize(m, d, &lin, &err) == 0, "linearise 300: %s", err.msg);
  setenv("HERTZ_MAX_LINEAR_GFLOP", "5", 1);
  err = (hz_error){0};
  rc = hz_modes_of(m, &lin, &mo, &r, &err);
  CHECK(rc == HZ_ERR_INPUT && strstr(err.msg, "of 300 DOFs costs about 5.4 GFLOP, above the limit "
                                              "of 5 GFLOP (raise it with HERTZ_MAX_LINEAR_GFLOP)"),
        "300 DOFs at 5 GFLOP: rc %d '%s'", rc, err.msg);
  setenv("HERTZ_MAX_LINEAR_GFLOP", "6", 1);
  err = (hz_error){0};
  rc = hz_modes_of(m, &lin, &mo, &r, &err);
  CHECK(rc == 0 && r.nmode == 300 && r.method == HZ_MODES_STATE_SPACE,
        "300 DOFs at 6 GFLOP: rc %d, %d modes: %s", rc, r.nmode, err.msg);
  /* the lowest mode of a fixed-free chain of n unit masses and springs k: w = 2 sqrt(k) sin(pi /
   * (2 (2n + 1))) (the damping c = 1 moves it by far less than the tolerance) */
  if (rc == 0)
    CHECK_REL(r.freq_hz[0], 2 * sqrt(1e4) * sin(M_PI / (2 * (2 * 300 + 1))) / (2 * M_PI), 1e-6,
              "chain 300: lowest frequency, Hz");
  hz_modes_free(&r);

  /* 3. FRF: its cost is the first factorisation times the frequencies */
  enum { NF = 1000000 };
  double* f = malloc(NF * sizeof *f);
  double* re = malloc(NF * sizeof *re);
  double* im = malloc(NF * sizeof *im);
  for (int k = 0; k < NF; k++) f[k] = 1.0 + k * 1e-3;
  setenv("HERTZ_MAX_LINEAR_GFLOP", "1", 1);
  err = (hz_error){0};
  rc = hz_frf(m, &lin, 0, 1, f, NF, re, im, &err);
  CHECK(rc == HZ_ERR_INPUT &&
            strstr(err.msg, "frf: 1000000 frequencies of the 300-DOF dynamic stiffness cost about ") &&
            strstr(err.msg, "above the limit of 1 GFLOP (raise it with HERTZ_MAX_LINEAR_GFLOP, or "
                            "ask for fewer points)"),
        "frf 1e6 points: rc %d '%s'", rc, err.msg);
  if (rc == HZ_ERR_INPUT) printf("  ok  refused: %s\n", err.msg);
  err = (hz_error){0};
  rc = hz_frf(m, &lin, 0, 1, f, 50, re, im, &err);
  CHECK(rc == 0, "frf 50 points under the budget: %s", err.msg);
  unsetenv("HERTZ_MAX_LINEAR_GFLOP");

  /* 4. the cancel check: polled once per frequency, the FRF stops at the 11th */
  polls = 0, cancel_after = 10;
  hz_linear_set_cancel(count_polls, NULL);
  err = (hz_error){0};
  rc = hz_frf(m, &lin, 0, 1, f, 50, re, im, &err);
  CHECK(rc == HZ_ERR_CANCELLED && strcmp(err.msg, "frf: cancelled at 1.01 Hz (10 of 50 frequencies)") == 0,
        "frf cancelled: rc %d '%s'", rc, err.msg);
  /* ... and the linearisation between its samples (a rotating model averages 1024) */
  hz_linearization lin2;
  polls = 0, cancel_after = 3;
  hz_model* g = hzt_model("models/gearbox_24dof.lua", NULL, 0);
  hz_data* gd = hz_data_new(g, &err);
  double* y = calloc((size_t)g->nstate, sizeof *y);
  memcpy(y, g->q0, (size_t)g->ndof * sizeof *y);
  memcpy(y + g->ndof, g->v0, (size_t)g->ndof * sizeof *y);
  hz_point_options po = {.samples = 1024};
  err = (hz_error){0};
  rc = hz_linearize(g, gd, y, &po, &lin2, &err);
  CHECK(rc == HZ_ERR_CANCELLED && strcmp(err.msg, "linearisation: cancelled (sample 3 of 1024)") == 0,
        "linearisation cancelled: rc %d '%s'", rc, err.msg);
  /* and nothing is cancelled once the check is removed */
  hz_linear_set_cancel(NULL, NULL);
  err = (hz_error){0};
  rc = hz_linearize(g, gd, y, &po, &lin2, &err);
  CHECK(rc == 0 && lin2.n == g->ndof, "linearisation after the check is removed: %s", err.msg);
  hz_linearization_free(&lin2);
  free(y);
  hz_data_free(gd);
  hz_model_free(g);

  free(f), free(re), free(im);
  hz_linearization_free(&lin);
  hz_data_free(d);
  hz_model_free(m);
  return hzt_finish();
}
