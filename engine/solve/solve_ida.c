/*
 * solve_ida.c — IDA (variable-order BDF) on the residual form
 *     r = [q' - v | v' - M^-1 (f + G^T lambda) | z' - rates | g(t, q, v)],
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
#include <sunmatrix/sunmatrix_sparse.h>

#include "internal.h"
#include "solve_sundials.h"
#include "sundials_compat.h"

typedef hz_sun_user ida_user;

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
  hz_sun_pattern(m, J);
  return hz_residual_jacobian(m, u->d, t, N_VGetArrayPointer(y), cj, SUNSparseMatrix_Data(J));
}

static int jac_dense(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector r,
                     SUNMatrix J, void* ud, N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)yp, (void)r, (void)t1, (void)t2, (void)t3;
  ida_user* u = ud;
  const hz_model* m = u->m;
  if (hz_residual_jacobian(m, u->d, t, N_VGetArrayPointer(y), cj, u->vals)) return -1;
  return hz_sun_dense(m, u->vals, J);
}

static int collect_stats(void* mem, hz_stats* st) {
  long v = 0;
  sunrealtype h = 0;
  int f = 0;
  f |= IDAGetNumSteps(mem, &v), st->steps = v;
  f |= IDAGetNumResEvals(mem, &v), st->rhs_evals = v;
  f |= IDAGetNumJacEvals(mem, &v), st->jac_evals = v;
  f |= IDAGetNumLinSolvSetups(mem, &v), st->lin_setups = v;
  f |= IDAGetNumErrTestFails(mem, &v), st->err_test_fails = v;
  f |= IDAGetNumNonlinSolvIters(mem, &v), st->nonlin_iters = v;
  st->lin_solves = v;
  f |= IDAGetNumNonlinSolvConvFails(mem, &v), st->nonlin_conv_fails = v;
  f |= IDAGetLastStep(mem, &h), st->last_step = h;
  return f;
}

static void last_step(void* mem, long* nst, double* t, double* h, int* q, long* netf) {
  if (IDAGetNumSteps(mem, nst) || IDAGetCurrentTime(mem, t) || IDAGetLastStep(mem, h) ||
      IDAGetLastOrder(mem, q) || IDAGetNumErrTestFails(mem, netf))
    *nst = 0;
}

typedef struct ida_step {
  ida_user u;
  SUNContext ctx;
  N_Vector y, yp, id, ele, w;
  SUNMatrix A;
  SUNLinearSolver LS;
  void* mem;
  double t_stop;
  hz_stats base; /* the counters before the latest re-initialisation (IDAReInit zeroes them) */
} ida_step;

static int advance(void* self, double tout, double* t) {
  ida_step* c = self;
  return IDASolve(c->mem, tout, t, c->y, c->yp, IDA_NORMAL);
}
static const double* state(void* self) { return N_VGetArrayPointer(((ida_step*)self)->y); }
static int stats(void* self, hz_stats* st) {
  const ida_step* c = self;
  int f = collect_stats(c->mem, st);
  hz_stats_add(st, &c->base);
  return f;
}
static void failure(void* self, double* t, const double** ele, const double** w) {
  ida_step* c = self;
  int f = IDAGetEstLocalErrors(c->mem, c->ele);
  f = f ? f : IDAGetErrWeights(c->mem, c->w);
  if (IDAGetCurrentTime(c->mem, t)) *t = NAN;
  *ele = f ? NULL : N_VGetArrayPointer(c->ele);
  *w = f ? NULL : N_VGetArrayPointer(c->w);
}
/* y' at (t, y) from the residual at y' = 0: r = -[v | M^-1 (f + G^T lambda) | z'] */
static int slope_at(ida_step* c, double t) {
  const hz_model* m = c->u.m;
  double* YP = N_VGetArrayPointer(c->yp);
  memset(YP, 0, (size_t)m->nstate * sizeof(double));
  if (hz_residual(m, c->u.d, t, N_VGetArrayPointer(c->y), YP, N_VGetArrayPointer(c->ele)))
    return -1;
  for (int i = 0; i < m->lamadr; i++) YP[i] = -N_VGetArrayPointer(c->ele)[i];
  return 0;
}

/* A fresh start at (t, y), order 1, first step h0, with consistent multipliers and y'. */
static int restart(void* self, double t, const double* y, double h0) {
  ida_step* c = self;
  hz_stats now = {0};
  if (collect_stats(c->mem, &now)) return -1;
  hz_stats_add(&c->base, &now);
  double* Y = N_VGetArrayPointer(c->y);
  if (Y != y) memcpy(Y, y, (size_t)c->u.m->nstate * sizeof *Y);
  hz_error e = {0};
  if (hz_consistent_multipliers(c->u.m, c->u.d, t, Y, &e) || slope_at(c, t)) return -1;
  c->u.nst_seen = 0;
  c->u.netf_base = c->base.err_test_fails;
  return IDAReInit(c->mem, t, c->y, c->yp) || IDASetInitStep(c->mem, h0) ||
         IDASetStopTime(c->mem, c->t_stop);
}

static void close_step(void* self) {
  ida_step* c = self;
  if (!c) return;
  if (c->mem) IDAFree(&c->mem);
  if (c->LS) (void)SUNLinSolFree(c->LS); /* clean-up: nothing to do if it fails */
  if (c->A) SUNMatDestroy(c->A);
  N_Vector vs[] = {c->y, c->yp, c->id, c->ele, c->w};
  for (int i = 0; i < 5; i++)
    if (vs[i]) N_VDestroy(vs[i]);
  free(c->u.vals);
  if (c->ctx) (void)SUNContext_Free(&c->ctx);
  free(c);
}

static int open_ida(const hz_model* m, hz_data* d, const hz_options* o, hz_stepper* st,
                    hz_error* err) {
  ida_step* c = calloc(1, sizeof *c);
  if (!c) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  c->u = (ida_user){.m = m, .d = d, .o = o, .last_step = last_step};
  int rc = 0, n = m->nstate, nx = m->lamadr; /* differential states: q, v, z */
  if (HZ_SUNCONTEXT_CREATE(&c->ctx)) {
    c->ctx = NULL;
    rc = hzu_error(err, HZ_ERR_MEMORY, "SUNContext_Create failed");
    goto fail;
  }
  c->y = N_VNew_Serial(n, c->ctx);
  c->yp = N_VNew_Serial(n, c->ctx);
  c->id = N_VNew_Serial(n, c->ctx);
  c->ele = N_VNew_Serial(n, c->ctx);
  c->w = N_VNew_Serial(n, c->ctx);
  c->u.vals = malloc((size_t)m->nnz * sizeof *c->u.vals);
  if (!c->y || !c->yp || !c->id || !c->ele || !c->w || !c->u.vals) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto fail;
  }
  hz_sun_small_vector_ops(c->y); /* y and yp are the templates IDA clones */
  hz_sun_small_vector_ops(c->yp);
  double* Y = N_VGetArrayPointer(c->y);
  memcpy(Y, d->y, (size_t)n * sizeof(double));
  if (slope_at(c, 0.0)) {
    rc = HZ_ERR_SOLVER; /* d->fail names the element and the state */
    goto fail;
  }
  double* ID = N_VGetArrayPointer(c->id);
  for (int i = 0; i < n; i++) ID[i] = i < nx ? 1.0 : 0.0;

  c->mem = IDACreate(c->ctx);
  c->u.mem = c->mem;
  if (!c->mem || IDAInit(c->mem, res, 0.0, c->y, c->yp) || IDASetUserData(c->mem, &c->u) ||
      IDAWFtolerances(c->mem, hz_sun_ewt) || IDASetMaxNumSteps(c->mem, o->max_steps) ||
      IDASetId(c->mem, c->id) || IDASetStopTime(c->mem, o->settle + o->t_end) ||
      (m->ncon && IDASetSuppressAlg(c->mem, SUNTRUE)) || HZ_SILENCE_IDA(c->mem, c->ctx)) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "IDA set-up failed");
    goto fail;
  }
  int f = hz_sun_linsol(m, o, c->y, c->ctx, &c->A, &c->LS) || IDASetLinearSolver(c->mem, c->LS, c->A);
  if (!f && (o->linsol == HZ_KLU || o->linsol == HZ_KLU_FULL))
    f = IDASetJacFn(c->mem, jac_sparse); /* IDA: KLU on the whole matrix */
  else if (!f && !o->fd_jacobian)
    f = IDASetJacFn(c->mem, jac_dense);
  if (f) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "IDA linear solver set-up failed");
    goto fail;
  }
  c->t_stop = o->settle + o->t_end;
  *st = (hz_stepper){c, advance, state, stats, failure, close_step, restart};
  return 0;
fail:
  close_step(c);
  return rc;
}

const hz_integrator hz_integrator_ida = {
    "ida", "IDA", HZ_SOLVER_CONSTRAINTS | HZ_SOLVER_IMPLICIT | HZ_SOLVER_LINSOL, open_ida};
