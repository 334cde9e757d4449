/*
 * solve_ida.c — IDA (variable-order BDF) on the residual form
 *     r = [q' - v | v' - M^-1 (f + G^T lambda) | g(t, q, v)],
 * for models with algebraic constraints (and on unconstrained ones, for comparison).
 *
 * The constraints are velocity-level, so the system is index 2 in Hessenberg form: multipliers
 * are marked algebraic and left out of the error test (IDASetSuppressAlg), and the engine supplies
 * consistent initial multipliers itself (hz_consistent_multipliers) because IDACalcIC cannot
 * solve for a multiplier that g does not contain.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "internal.h"
#include "sundials_compat.h"

typedef struct ida_user {
  const hz_model* m;
  hz_data* d;
  const hz_options* o;
  double* vals; /* (nnz) */
} ida_user;

static int res(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* ud) {
  ida_user* u = ud;
  return hz_residual(u->m, u->d, t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
                     N_VGetArrayPointer(r))
             ? -1
             : 0;
}

static int jac_sparse(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector r,
                      SUNMatrix J, void* ud, N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)yp, (void)r, (void)t1, (void)t2, (void)t3;
  ida_user* u = ud;
  const hz_model* m = u->m;
  sunindextype* cp = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rv = SUNSparseMatrix_IndexValues(J);
  for (int c = 0; c <= m->nstate; c++) cp[c] = m->colptr[c];
  for (int s = 0; s < m->nnz; s++) rv[s] = m->rowval[s];
  return hz_residual_jacobian(m, u->d, t, N_VGetArrayPointer(y), cj, SUNSparseMatrix_Data(J));
}

static int jac_dense(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector r,
                     SUNMatrix J, void* ud, N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)yp, (void)r, (void)t1, (void)t2, (void)t3;
  ida_user* u = ud;
  const hz_model* m = u->m;
  if (hz_residual_jacobian(m, u->d, t, N_VGetArrayPointer(y), cj, u->vals)) return -1;
  SUNMatZero(J);
  for (int c = 0; c < m->nstate; c++) {
    sunrealtype* col = SUNDenseMatrix_Column(J, c);
    for (int s = m->colptr[c]; s < m->colptr[c + 1]; s++) col[m->rowval[s]] = u->vals[s];
  }
  return 0;
}

static int ewt(N_Vector y, N_Vector w, void* ud) {
  ida_user* u = ud;
  hz_error_weights(u->m, u->o, N_VGetArrayPointer(y), N_VGetArrayPointer(w));
  return 0;
}

static void collect_stats(void* mem, hz_stats* st) {
  long v;
  sunrealtype h;
  IDAGetNumSteps(mem, &v), st->steps = v;
  IDAGetNumResEvals(mem, &v), st->rhs_evals = v;
  IDAGetNumJacEvals(mem, &v), st->jac_evals = v;
  IDAGetNumLinSolvSetups(mem, &v), st->lin_setups = v;
  IDAGetNumErrTestFails(mem, &v), st->err_test_fails = v;
  IDAGetNumNonlinSolvIters(mem, &v), st->nonlin_iters = v;
  st->lin_solves = v;
  IDAGetNumNonlinSolvConvFails(mem, &v), st->nonlin_conv_fails = v;
  IDAGetLastStep(mem, &h), st->last_step = h;
}

int hz_run_ida(const hz_model* m, hz_data* d, const hz_options* o, hz_sampler* s, hz_error* err) {
  SUNContext ctx = NULL;
  N_Vector y = NULL, yp = NULL, id = NULL, ele = NULL, w = NULL;
  SUNMatrix A = NULL;
  SUNLinearSolver LS = NULL;
  void* mem = NULL;
  ida_user u = {m, d, o, NULL};
  int rc = 0, n = m->nstate, nd = m->ndof;
  if (HZ_SUNCONTEXT_CREATE(&ctx)) return hzu_error(err, HZ_ERR_MEMORY, "SUNContext_Create failed");
  y = N_VNew_Serial(n, ctx);
  yp = N_VNew_Serial(n, ctx);
  id = N_VNew_Serial(n, ctx);
  ele = N_VNew_Serial(n, ctx);
  w = N_VNew_Serial(n, ctx);
  u.vals = malloc((size_t)m->nnz * sizeof *u.vals);
  if (!y || !yp || !id || !ele || !w || !u.vals) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  double* Y = N_VGetArrayPointer(y);
  double* YP = N_VGetArrayPointer(yp);
  memcpy(Y, d->y, (size_t)n * sizeof(double));
  /* y' from the residual at y' = 0: r = -[v | M^-1 (f + G^T lambda)] */
  memset(YP, 0, (size_t)n * sizeof(double));
  if (hz_residual(m, d, 0.0, Y, YP, N_VGetArrayPointer(ele))) {
    hz_explain_failure(m, d, "IDA", 0, 0.0, NULL, NULL, err);
    rc = HZ_ERR_SOLVER;
    goto done;
  }
  for (int i = 0; i < 2 * nd; i++) YP[i] = -N_VGetArrayPointer(ele)[i];
  double* ID = N_VGetArrayPointer(id);
  for (int i = 0; i < n; i++) ID[i] = i < 2 * nd ? 1.0 : 0.0;

  mem = IDACreate(ctx);
  if (!mem || IDAInit(mem, res, 0.0, y, yp) || IDASetUserData(mem, &u) ||
      IDAWFtolerances(mem, ewt) || IDASetMaxNumSteps(mem, o->max_steps) || IDASetId(mem, id) ||
      IDASetStopTime(mem, o->settle + o->t_end) ||
      (m->ncon && IDASetSuppressAlg(mem, SUNTRUE))) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "IDA set-up failed");
    goto done;
  }
  HZ_SILENCE_IDA(mem, ctx);
  if (o->linsol == HZ_KLU) {
    A = SUNSparseMatrix(n, n, m->nnz, CSC_MAT, ctx);
    LS = A ? SUNLinSol_KLU(y, A, ctx) : NULL;
  } else {
    A = SUNDenseMatrix(n, n, ctx);
    LS = A ? SUNLinSol_Dense(y, A, ctx) : NULL;
  }
  if (!LS || IDASetLinearSolver(mem, LS, A)) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "IDA linear solver set-up failed");
    goto done;
  }
  if (o->linsol == HZ_KLU) IDASetJacFn(mem, jac_sparse);
  else if (!o->fd_jacobian) IDASetJacFn(mem, jac_dense);

  /* settling is integrated in output-interval chunks too, so that --max-steps means the same
   * (steps between two output times) whether or not the interval is recorded */
  long ns = hz_sample_count(o), nsettle = (long)ceil(o->settle * o->fs - 1e-9);
  double t = 0.0, last_wall = 0.0;
  for (long k = -nsettle; k < ns; k++) {
    double tk = k < 0 ? o->settle + (double)k / o->fs : hz_sample_time(o, k);
    if (tk < 0) tk = 0;
    if (tk > t) {
      int flag = IDASolve(mem, tk, &t, y, yp, IDA_NORMAL);
      if (flag < 0) {
        collect_stats(mem, &d->stats);
        IDAGetEstLocalErrors(mem, ele);
        IDAGetErrWeights(mem, w);
        IDAGetCurrentTime(mem, &t);
        hz_explain_failure(m, d, "IDA", flag, t, N_VGetArrayPointer(ele), N_VGetArrayPointer(w),
                           err);
        rc = HZ_ERR_SOLVER;
        break;
      }
    }
    if (k >= 0 && hz_sampler_take(s, tk, Y)) {
      rc = d->fail.set ? (hz_explain_failure(m, d, "IDA", 0, tk, NULL, NULL, err), HZ_ERR_SOLVER)
                       : hzu_error(err, HZ_ERR_IO, "the sample callback stopped the run");
      break;
    }
    hz_progress(o, tk, &last_wall);
  }
  hz_progress_end(o);
  if (!rc) collect_stats(mem, &d->stats);
  memcpy(d->y, Y, (size_t)n * sizeof(double));
done:
  if (mem) IDAFree(&mem);
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  N_Vector vs[] = {y, yp, id, ele, w};
  for (int i = 0; i < 5; i++)
    if (vs[i]) N_VDestroy(vs[i]);
  free(u.vals);
  SUNContext_Free(&ctx);
  return rc;
}
