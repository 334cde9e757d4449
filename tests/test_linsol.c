/*
 * test_linsol.c — the reduced KLU solver (engine/solve/linsol_reduced.c) solves CVODE's Newton systems
 * M x = b, M = I - gamma J, as well as KLU on the whole matrix does: on the faulted gearbox's
 * Jacobian, on a 1,050-DOF shaft chain and on a model with element states, for gamma from tiny to far beyond any step the
 * integrator takes, after refactorizations with a new J, and with the result written over the
 * right-hand side.  The residual is computed with the full matrix on the engine's pattern,
 * independently of the elimination; SUNDIALS' KLU module on the full 2n x 2n matrix is the
 * yardstick (at large gamma both lose digits to the conditioning of M).
 */
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "solve_sundials.h"
#include "sundials_compat.h"
#include "hertz_linear.h"
#include "test_util.h"

/* ||M x - b||_inf / ||b||_inf with M = I - gamma J on the CSC pattern */
static double residual(const hz_model* m, const double* J, double gamma, const double* x,
                       const double* b, double* r) {
  int n = m->nstate;
  for (int i = 0; i < n; i++) r[i] = x[i] - b[i];
  for (int c = 0; c < n; c++)
    for (int s = m->colptr[c]; s < m->colptr[c + 1]; s++) r[m->rowval[s]] -= gamma * J[s] * x[c];
  double rmax = 0, bmax = 0;
  for (int i = 0; i < n; i++) rmax = fmax(rmax, fabs(r[i])), bmax = fmax(bmax, fabs(b[i]));
  return rmax / bmax;
}

static void fill(const hz_model* m, double* b, int k) {
  for (int i = 0; i < m->nstate; i++) b[i] = cos(0.7 * i + k) * (i < m->ndof ? 1e-6 : 1e-3);
}

static void check_model(const char* path, const hz_override* sets, int nset, const char* what) {
  hz_model* m = hzt_model(path, sets, nset);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  SUNContext ctx;
  HZ_SUNCONTEXT_CREATE(&ctx);
  int n = m->nstate;
  double* y = calloc((size_t)n, sizeof *y);
  double* r = calloc((size_t)n, sizeof *r);
  double* keep = calloc((size_t)n, sizeof *keep);
  hz_initial_state(m, y);
  if (m->start == HZ_START_STATIC) { /* where the model's runs begin */
    hz_static_options so;
    hz_static_options_default(&so);
    CHECK(hz_static_solve(m, d, &so, y, NULL, &err) == 0, "%s: %s", what, err.msg);
  }
  hz_sun_user u = {.m = m, .d = d};
  u.vals = calloc((size_t)m->nnz, sizeof *u.vals);
  hz_jacobian(m, d, 0.0, y, u.vals);
  N_Vector b = N_VNew_Serial(n, ctx), x = N_VNew_Serial(n, ctx);
  double *B = N_VGetArrayPointer(b), *X = N_VGetArrayPointer(x);
  SUNLinearSolver LS = hz_sun_reduced_klu(m, &u, ctx);
  SUNMatrix A = SUNSparseMatrix(n, n, m->nnz, CSC_MAT, ctx);
  SUNLinearSolver full = SUNLinSol_KLU(b, A, ctx);
  CHECK(LS && full, "%s: no solver", what);
  SUNLinSolInitialize(LS), SUNLinSolInitialize(full);
  const double gammas[] = {1e-9, 2e-6, 1e-5, 1e-4, 1e-3, 1e-2};
  int failures = 0, worse = 0, cases = 0;
  double worst_small = 0, worst_ratio = 0;
  for (int round = 0; round < 2; round++) {
    if (round == 1) { /* a new J (a moved state): the setups now refactor */
      for (int i = 0; i < m->ndof; i++) y[i] += 1e-6 * sin(i + 1.0);
      hz_jacobian(m, d, 0.01, y, u.vals);
    }
    for (int k = 0; k < (int)(sizeof gammas / sizeof *gammas); k++) {
      double g = u.gamma = gammas[k];
      failures += SUNLinSolSetup(LS, NULL) != SUNLS_SUCCESS;
      fill(m, B, k);
      failures += SUNLinSolSolve(LS, NULL, x, b, 0.0) != SUNLS_SUCCESS;
      double ours = residual(m, u.vals, g, X, B, r);
      /* in place: the solution over the right-hand side */
      memcpy(keep, X, (size_t)n * sizeof *keep);
      failures += SUNLinSolSolve(LS, NULL, b, b, 0.0) != SUNLS_SUCCESS;
      failures += memcmp(keep, B, (size_t)n * sizeof *keep) != 0;
      /* the yardstick: KLU on M itself */
      hz_sun_pattern(m, A);
      double* a = SUNSparseMatrix_Data(A);
      for (int s = 0; s < m->nnz; s++) a[s] = -g * u.vals[s];
      for (int i = 0; i < n; i++) a[m->diag_slot[i]] += 1.0;
      fill(m, B, k);
      failures += SUNLinSolSetup(full, A) != SUNLS_SUCCESS;
      failures += SUNLinSolSolve(full, A, x, b, 0.0) != SUNLS_SUCCESS;
      double theirs = residual(m, u.vals, g, X, B, r);
      cases++;
      if (g <= 1e-4) worst_small = fmax(worst_small, ours);
      worst_ratio = fmax(worst_ratio, ours / fmax(theirs, 1e-15));
      /* at the loaded operating point (ball contacts closed) the half-size system carries the
       * contact stiffness through its Schur complement: 25-35x full KLU's roundoff, depending on
       * the digits of the static state (the absolute bound below is the accuracy that matters) */
      if (ours > fmax(50 * theirs, 1e-14)) {
        worse++;
        printf("  gamma %g: residual %.3g, full KLU %.3g\n", g, ours, theirs);
      }
    }
  }
  CHECK(failures == 0, "%s: %d setups, solves or in-place solves failed", what, failures);
  CHECK(worse == 0, "%s: %d of %d systems solved less accurately than full KLU (> 50x)", what,
        worse, cases);
  CHECK(worst_small < 3e-11, "%s: relative residual %.3g at gamma <= 1e-4 (want < 3e-11)", what,
        worst_small);
  printf(
      "  --  %s: %d states through %d DOFs; residual <= %.2g for gamma <= 1e-4, at most %.2gx "
      "full KLU's over %d systems\n",
      what, n, m->ndof, worst_small, worst_ratio, cases);
  SUNLinSolFree(LS), SUNLinSolFree(full);
  SUNMatDestroy(A);
  N_VDestroy(b), N_VDestroy(x);
  SUNContext_Free(&ctx);
  free(u.vals), free(y), free(r), free(keep);
  hz_data_free(d);
  hz_model_free(m);
}

/* LAPACK's dense LU (engine/solve/linsol_lapack.c) against SUNDIALS' own dense LU on the same
 * Newton matrices: the same residual to round-off, and a singular matrix refused. */
static void check_lapack(const char* path, const hz_override* sets, int nset, const char* what) {
  hz_model* m = hzt_model(path, sets, nset);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  SUNContext ctx;
  HZ_SUNCONTEXT_CREATE(&ctx);
  int n = m->nstate;
  double* y = calloc((size_t)n, sizeof *y);
  double* J = calloc((size_t)m->nnz, sizeof *J);
  double* r = calloc((size_t)n, sizeof *r);
  hz_initial_state(m, y);
  hz_jacobian(m, d, 0.0, y, J);
  N_Vector b = N_VNew_Serial(n, ctx), x = N_VNew_Serial(n, ctx);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx), A2 = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver lap = hz_sun_lapack_dense(n, ctx), ref = SUNLinSol_Dense(b, A2, ctx);
  CHECK(lap && ref, "%s: no solver", what);
  const double gammas[] = {1e-9, 1e-5, 1e-3};
  double worst = 0, worst_ref = 0;
  int failures = 0;
  for (int k = 0; k < 3; k++) {
    double g = gammas[k];
    for (int pass = 0; pass < 2; pass++) {
      SUNMatrix M = pass ? A2 : A;
      SUNLinearSolver LS = pass ? ref : lap;
      hz_sun_dense(m, J, M);
      for (int c = 0; c < n; c++) {
        double* col = SUNDenseMatrix_Column(M, c);
        for (int i = 0; i < n; i++) col[i] *= -g;
        col[c] += 1.0;
      }
      fill(m, N_VGetArrayPointer(b), k);
      failures += SUNLinSolSetup(LS, M) != SUNLS_SUCCESS;
      failures += SUNLinSolSolve(LS, M, x, b, 0.0) != SUNLS_SUCCESS;
      double res = residual(m, J, g, N_VGetArrayPointer(x), N_VGetArrayPointer(b), r);
      if (pass) worst_ref = fmax(worst_ref, res);
      else worst = fmax(worst, res);
    }
  }
  CHECK(failures == 0, "%s: %d LAPACK/dense setups or solves failed", what, failures);
  CHECK(worst < fmax(10 * worst_ref, 1e-14), "%s: LAPACK residual %.3g, SUNDIALS dense %.3g", what,
        worst, worst_ref);
  SUNMatZero(A); /* singular: dgetrf's info > 0 is a recoverable factorization failure */
  CHECK(SUNLinSolSetup(lap, A) == SUNLS_LUFACT_FAIL, "%s: a zero matrix was not refused", what);
  printf("  --  %s: LAPACK dense residual %.2g (SUNDIALS dense %.2g)\n", what, worst, worst_ref);
  SUNLinSolFree(lap), SUNLinSolFree(ref);
  SUNMatDestroy(A), SUNMatDestroy(A2);
  N_VDestroy(b), N_VDestroy(x);
  SUNContext_Free(&ctx);
  free(y), free(J), free(r);
  hz_data_free(d);
  hz_model_free(m);
}

int main(void) {
  hz_override faulted[3] = {{"defect", "inner"}, {"spall", "true"}, {"spall_width_mm", "10"}};
  check_model("models/gearbox_24dof.lua", faulted, 3, "gearbox (inner defect, spall)");
  hz_override chain[1] = {{"nodes", "300"}};
  check_model("bench/models/shaft_chain.lua", chain, 1, "shaft chain, 1,050 DOF");
  check_lapack("models/gearbox_24dof.lua", faulted, 3, "gearbox (inner defect, spall)");
  /* element states ride in the reduced system: the filters' rows read q and v */
  check_model("tests/models/lowpass.lua", NULL, 0, "sensor filters (4 element states)");
  return hzt_finish();
}
