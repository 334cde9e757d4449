/*
 * solve_cvode.c — CVODE (variable-order BDF, Newton) with one of four linear solvers:
 *
 *   klu       the default: KLU on the system left once the q rows are eliminated (velocities
 *             and element states: linsol_reduced.c);
 *             the linear-system function only keeps J and gamma for it
 *   klu-full  KLU on the whole Newton matrix I - gamma J, which the linear-system function
 *             writes on the cached pattern itself
 *   dense     SUNDIALS' dense LU, with the analytic Jacobian or SUNDIALS' difference quotients
 *   lapack    LAPACK's blocked dense LU (linsol_lapack.c), the same Jacobian as dense
 *
 * In all four the Jacobian is evaluated only when CVODE asks (jok false); the pattern never
 * changes, so KLU analyses it once and afterwards only refactors.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "internal.h"
#include "solve_sundials.h"
#include "sundials_compat.h"

typedef hz_sun_user cv_user;

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
  cv_user* u = ud;
  return hz_rhs(u->m, u->d, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? -1 : 0;
}

/* J in u->vals, re-evaluated only when CVODE asks (jok false); both linear-system functions */
static int keep_jacobian(cv_user* u, sunrealtype t, N_Vector y, sunbooleantype jok,
                         sunbooleantype* jcur) {
  *jcur = !jok;
  if (jok) return 0;
  u->jac_evals++;
  return hz_jacobian(u->m, u->d, t, N_VGetArrayPointer(y), u->vals) ? -1 : 0;
}

/* The Newton matrix I - gamma J on the cached pattern, in place of CVODE's own assembly (which
 * zeroes the matrix, calls the Jacobian, copies it aside, copies it back and adds the identity
 * with a search for the diagonal): J is kept in u->vals and re-evaluated only when CVODE asks
 * (jok false). The arithmetic is the same: (-gamma J) + 1 on the diagonal. */
static int linsys_sparse(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix A, sunbooleantype jok,
                         sunbooleantype* jcur, sunrealtype gamma, void* ud, N_Vector t1,
                         N_Vector t2, N_Vector t3) {
  (void)fy, (void)t1, (void)t2, (void)t3;
  cv_user* u = ud;
  const hz_model* m = u->m;
  if (keep_jacobian(u, t, y, jok, jcur)) return -1;
  if (!u->pattern_set) { /* SUNDIALS leaves A's index arrays alone on this path */
    hz_sun_pattern(m, A);
    u->pattern_set = 1;
  }
  sunrealtype* a = SUNSparseMatrix_Data(A);
  const double* j = u->vals;
  for (int s = 0; s < m->nnz; s++) a[s] = -gamma * j[s];
  for (int i = 0; i < m->nstate; i++) a[m->diag_slot[i]] += 1.0;
  return 0;
}

/* The reduced KLU solver's half of the linear system: it needs only J (kept in u->vals, and
 * re-evaluated when CVODE asks) and gamma; it builds and factors its own matrix. */
static int linsys_reduced(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix A, sunbooleantype jok,
                          sunbooleantype* jcur, sunrealtype gamma, void* ud, N_Vector t1,
                          N_Vector t2, N_Vector t3) {
  (void)fy, (void)A, (void)t1, (void)t2, (void)t3;
  cv_user* u = ud;
  if (keep_jacobian(u, t, y, jok, jcur)) return -1;
  u->gamma = gamma;
  return 0;
}

static int jac_dense(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* ud, N_Vector t1,
                     N_Vector t2, N_Vector t3) {
  (void)fy, (void)t1, (void)t2, (void)t3;
  cv_user* u = ud;
  const hz_model* m = u->m;
  if (hz_jacobian(m, u->d, t, N_VGetArrayPointer(y), u->vals)) return -1;
  return hz_sun_dense(m, u->vals, J);
}

/* Every getter's flag is checked: 0, or non-zero if any failed. */
static int collect_stats(void* mem, hz_stats* st) {
  long v = 0;
  sunrealtype h = 0;
  int f = 0;
  f |= CVodeGetNumSteps(mem, &v), st->steps = v;
  f |= CVodeGetNumRhsEvals(mem, &v), st->rhs_evals = v;
  f |= CVodeGetNumJacEvals(mem, &v), st->jac_evals = v;
  f |= CVodeGetNumLinSolvSetups(mem, &v), st->lin_setups = v;
  f |= CVodeGetNumErrTestFails(mem, &v), st->err_test_fails = v;
  f |= CVodeGetNumNonlinSolvIters(mem, &v), st->nonlin_iters = v;
  st->lin_solves = v; /* one direct solve per Newton iteration */
  f |= CVodeGetNumNonlinSolvConvFails(mem, &v), st->nonlin_conv_fails = v;
  f |= CVodeGetLastStep(mem, &h), st->last_step = h;
  return f;
}

/* for the step hook; on a failed getter it reports no new step */
static void last_step(void* mem, long* nst, double* t, double* h, int* q, long* netf) {
  if (CVodeGetNumSteps(mem, nst) || CVodeGetCurrentTime(mem, t) || CVodeGetLastStep(mem, h) ||
      CVodeGetLastOrder(mem, q) || CVodeGetNumErrTestFails(mem, netf))
    *nst = 0;
}

typedef struct cvode_step {
  cv_user u; /* first: the callbacks' user data, which the reduced solver points into */
  SUNContext ctx;
  N_Vector y, ele, w;
  SUNMatrix A;
  SUNLinearSolver LS;
  void* mem;
  double t_stop;
  hz_stats base; /* the counters before the latest re-initialisation (CVodeReInit zeroes them) */
} cvode_step;

static int advance(void* self, double tout, double* t) {
  cvode_step* c = self;
  return CVode(c->mem, tout, c->y, t, CV_NORMAL);
}
static const double* state(void* self) { return N_VGetArrayPointer(((cvode_step*)self)->y); }
static int stats(void* self, hz_stats* st) {
  const cvode_step* c = self;
  int f = collect_stats(c->mem, st);
  hz_stats_add(st, &c->base);
  if (c->u.jac_evals) st->jac_evals = c->u.jac_evals; /* the linear-system path counts them */
  return f;
}
/* A fresh start at (t, y), order 1, first step h0: the history that failed is dropped. */
static int restart(void* self, double t, const double* y, double h0) {
  cvode_step* c = self;
  hz_stats now = {0};
  if (collect_stats(c->mem, &now)) return -1;
  hz_stats_add(&c->base, &now);
  double* Y = N_VGetArrayPointer(c->y);
  if (Y != y) memcpy(Y, y, (size_t)c->u.m->nstate * sizeof *Y);
  c->u.nst_seen = 0;
  c->u.netf_base = c->base.err_test_fails;
  return CVodeReInit(c->mem, t, c->y) || CVodeSetInitStep(c->mem, h0) ||
         CVodeSetStopTime(c->mem, c->t_stop);
}
static void failure(void* self, double* t, const double** ele, const double** w) {
  cvode_step* c = self;
  int f = CVodeGetEstLocalErrors(c->mem, c->ele);
  f |= CVodeGetErrWeights(c->mem, c->w);
  if (CVodeGetCurrentTime(c->mem, t)) *t = NAN;
  /* without both vectors the report names no state */
  *ele = f ? NULL : N_VGetArrayPointer(c->ele);
  *w = f ? NULL : N_VGetArrayPointer(c->w);
}
static void close_step(void* self) {
  cvode_step* c = self;
  if (!c) return;
  if (c->mem) CVodeFree(&c->mem);
  if (c->LS) (void)SUNLinSolFree(c->LS); /* clean-up: nothing to do if it fails */
  if (c->A) SUNMatDestroy(c->A);
  if (c->y) N_VDestroy(c->y);
  if (c->ele) N_VDestroy(c->ele);
  if (c->w) N_VDestroy(c->w);
  free(c->u.vals);
  if (c->ctx) (void)SUNContext_Free(&c->ctx);
  free(c);
}

static int open_cvode(const hz_model* m, hz_data* d, const hz_options* o, hz_stepper* st,
                      hz_error* err) {
  cvode_step* c = calloc(1, sizeof *c);
  if (!c) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  c->u = (cv_user){.m = m, .d = d, .o = o, .last_step = last_step};
  int rc = 0, n = m->nstate;
  if (HZ_SUNCONTEXT_CREATE(&c->ctx)) {
    c->ctx = NULL;
    rc = hzu_error(err, HZ_ERR_MEMORY, "SUNContext_Create failed");
    goto fail;
  }
  c->y = N_VNew_Serial(n, c->ctx);
  c->ele = N_VNew_Serial(n, c->ctx);
  c->w = N_VNew_Serial(n, c->ctx);
  c->u.vals = malloc((size_t)m->nnz * sizeof *c->u.vals);
  if (!c->y || !c->ele || !c->w || !c->u.vals) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto fail;
  }
  hz_sun_small_vector_ops(c->y); /* the template every internal vector is cloned from */
  memcpy(N_VGetArrayPointer(c->y), d->y, (size_t)n * sizeof(double));
  c->mem = CVodeCreate(CV_BDF, c->ctx);
  c->u.mem = c->mem;
  if (!c->mem || CVodeInit(c->mem, rhs, 0.0, c->y) || CVodeSetUserData(c->mem, &c->u) ||
      CVodeWFtolerances(c->mem, hz_sun_ewt) || CVodeSetMaxNumSteps(c->mem, o->max_steps) ||
      CVodeSetStopTime(c->mem, o->settle + o->t_end) || HZ_SILENCE_CVODE(c->mem, c->ctx)) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "CVODE set-up failed");
    goto fail;
  }
  if (o->linsol == HZ_KLU) {
    /* the reduced system: CVODE wants a matrix for a direct solver, and never looks into it */
    c->A = SUNSparseMatrix(1, 1, 1, CSC_MAT, c->ctx);
    c->LS = c->A ? hz_sun_reduced_klu(m, &c->u, c->ctx) : NULL;
  } else if (hz_sun_linsol(m, o, c->y, c->ctx, &c->A, &c->LS)) {
    c->LS = NULL;
  }
  int f = !c->LS || CVodeSetLinearSolver(c->mem, c->LS, c->A);
  if (!f) {
    if (o->linsol == HZ_KLU)
      f = CVodeSetLinSysFn(c->mem, linsys_reduced);
    else if (o->linsol == HZ_KLU_FULL)
      f = CVodeSetLinSysFn(c->mem, linsys_sparse);
    else if (!o->fd_jacobian)
      f = CVodeSetJacFn(c->mem, jac_dense);
  }
  if (f) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "CVODE linear solver set-up failed");
    goto fail;
  }
  c->t_stop = o->settle + o->t_end;
  *st = (hz_stepper){c, advance, state, stats, failure, close_step, restart};
  return 0;
fail:
  close_step(c);
  return rc;
}

const hz_integrator hz_integrator_cvode = {"cvode", "CVODE", HZ_SOLVER_IMPLICIT | HZ_SOLVER_LINSOL,
                                           open_cvode};
