/*
 * solve_cvode.c — CVODE (variable-order BDF, Newton) with KLU on the cached pattern, or dense.
 *
 * CVODE zeroes the sparse matrix before each Jacobian call, index arrays included, so the
 * callback copies the cached colptr/rowval every time; the pattern itself never changes, so KLU
 * analyses it once and afterwards only refactors.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "internal.h"
#include "sundials_compat.h"

typedef struct cv_user {
  const hz_model* m;
  hz_data* d;
  const hz_options* o;
  double* vals; /* (nnz) scratch for the dense path */
} cv_user;

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
  cv_user* u = ud;
  return hz_rhs(u->m, u->d, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? -1 : 0;
}

static int jac_sparse(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* ud,
                      N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)fy, (void)t1, (void)t2, (void)t3;
  cv_user* u = ud;
  const hz_model* m = u->m;
  sunindextype* cp = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rv = SUNSparseMatrix_IndexValues(J);
  for (int c = 0; c <= m->nstate; c++) cp[c] = m->colptr[c];
  for (int s = 0; s < m->nnz; s++) rv[s] = m->rowval[s];
  return hz_jacobian(m, u->d, t, N_VGetArrayPointer(y), SUNSparseMatrix_Data(J));
}

static int jac_dense(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* ud, N_Vector t1,
                     N_Vector t2, N_Vector t3) {
  (void)fy, (void)t1, (void)t2, (void)t3;
  cv_user* u = ud;
  const hz_model* m = u->m;
  if (hz_jacobian(m, u->d, t, N_VGetArrayPointer(y), u->vals)) return -1;
  SUNMatZero(J);
  for (int c = 0; c < m->nstate; c++) {
    sunrealtype* col = SUNDenseMatrix_Column(J, c);
    for (int s = m->colptr[c]; s < m->colptr[c + 1]; s++) col[m->rowval[s]] = u->vals[s];
  }
  return 0;
}

static int ewt(N_Vector y, N_Vector w, void* ud) {
  cv_user* u = ud;
  hz_error_weights(u->m, u->o, N_VGetArrayPointer(y), N_VGetArrayPointer(w));
  return 0;
}

static void collect_stats(void* mem, hz_stats* st) {
  long v;
  sunrealtype h;
  CVodeGetNumSteps(mem, &v), st->steps = v;
  CVodeGetNumRhsEvals(mem, &v), st->rhs_evals = v;
  CVodeGetNumJacEvals(mem, &v), st->jac_evals = v;
  CVodeGetNumLinSolvSetups(mem, &v), st->lin_setups = v;
  CVodeGetNumErrTestFails(mem, &v), st->err_test_fails = v;
  CVodeGetNumNonlinSolvIters(mem, &v), st->nonlin_iters = v;
  st->lin_solves = v; /* one direct solve per Newton iteration */
  CVodeGetNumNonlinSolvConvFails(mem, &v), st->nonlin_conv_fails = v;
  CVodeGetLastStep(mem, &h), st->last_step = h;
}

int hz_run_cvode(const hz_model* m, hz_data* d, const hz_options* o, hz_sampler* s,
                 hz_error* err) {
  SUNContext ctx = NULL;
  N_Vector y = NULL, ele = NULL, w = NULL;
  SUNMatrix A = NULL;
  SUNLinearSolver LS = NULL;
  void* mem = NULL;
  cv_user u = {m, d, o, NULL};
  int rc = 0, n = m->nstate;
  if (HZ_SUNCONTEXT_CREATE(&ctx)) return hzu_error(err, HZ_ERR_MEMORY, "SUNContext_Create failed");
  y = N_VNew_Serial(n, ctx);
  ele = N_VNew_Serial(n, ctx);
  w = N_VNew_Serial(n, ctx);
  u.vals = malloc((size_t)m->nnz * sizeof *u.vals);
  if (!y || !ele || !w || !u.vals) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  memcpy(N_VGetArrayPointer(y), d->y, (size_t)n * sizeof(double));
  mem = CVodeCreate(CV_BDF, ctx);
  if (!mem || CVodeInit(mem, rhs, 0.0, y) || CVodeSetUserData(mem, &u) ||
      CVodeWFtolerances(mem, ewt) || CVodeSetMaxNumSteps(mem, o->max_steps) ||
      CVodeSetStopTime(mem, o->settle + o->t_end)) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "CVODE set-up failed");
    goto done;
  }
  HZ_SILENCE_CVODE(mem, ctx);
  if (o->linsol == HZ_KLU) {
    A = SUNSparseMatrix(n, n, m->nnz, CSC_MAT, ctx);
    LS = A ? SUNLinSol_KLU(y, A, ctx) : NULL;
  } else {
    A = SUNDenseMatrix(n, n, ctx);
    LS = A ? SUNLinSol_Dense(y, A, ctx) : NULL;
  }
  if (!LS || CVodeSetLinearSolver(mem, LS, A)) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "CVODE linear solver set-up failed");
    goto done;
  }
  if (o->linsol == HZ_KLU) CVodeSetJacFn(mem, jac_sparse);
  else if (!o->fd_jacobian) CVodeSetJacFn(mem, jac_dense);

  /* settling is integrated in output-interval chunks too, so that --max-steps means the same
   * (steps between two output times) whether or not the interval is recorded */
  long ns = hz_sample_count(o), nsettle = (long)ceil(o->settle * o->fs - 1e-9);
  double t = 0.0, last_wall = 0.0;
  for (long k = -nsettle; k < ns && !rc; k++) {
    double tk = k < 0 ? o->settle + (double)k / o->fs : hz_sample_time(o, k);
    if (tk < 0) tk = 0;
    if (tk > t) {
      int flag = CVode(mem, tk, y, &t, CV_NORMAL);
      if (flag < 0) {
        collect_stats(mem, &d->stats);
        CVodeGetEstLocalErrors(mem, ele);
        CVodeGetErrWeights(mem, w);
        CVodeGetCurrentTime(mem, &t);
        hz_explain_failure(m, d, "CVODE", flag, t, N_VGetArrayPointer(ele),
                           N_VGetArrayPointer(w), err);
        rc = HZ_ERR_SOLVER;
        break;
      }
    }
    if (k >= 0 && hz_sampler_take(s, tk, N_VGetArrayPointer(y))) {
      rc = d->fail.set ? (hz_explain_failure(m, d, "CVODE", 0, tk, NULL, NULL, err),
                          HZ_ERR_SOLVER)
                       : hzu_error(err, HZ_ERR_IO, "the sample callback stopped the run");
      break;
    }
    hz_progress(o, tk, &last_wall);
  }
  hz_progress_end(o);
  if (!rc) collect_stats(mem, &d->stats);
  memcpy(d->y, N_VGetArrayPointer(y), (size_t)n * sizeof(double));
done:
  if (mem) CVodeFree(&mem);
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (y) N_VDestroy(y);
  if (ele) N_VDestroy(ele);
  if (w) N_VDestroy(w);
  free(u.vals);
  SUNContext_Free(&ctx);
  return rc;
}
