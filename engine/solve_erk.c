/*
 * solve_erk.c — an explicit Runge-Kutta integrator (SUNDIALS ARKODE ERKStep, Verner 8(7)), for
 * comparison with the implicit BDF solvers.  This model class's fastest dynamics are oscillatory
 * and lightly damped (mesh and contact modes at ~10 kHz), so accuracy rather than stability may
 * set the step: measure, don't assume (bench/).  No Jacobian, no linear solver; unconstrained
 * models only.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include "internal.h"
#include "sundials_compat.h"

typedef struct erk_user {
  const hz_model* m;
  hz_data* d;
  const hz_options* o;
} erk_user;

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
  erk_user* u = ud;
  return hz_rhs(u->m, u->d, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? -1 : 0;
}

static int ewt(N_Vector y, N_Vector w, void* ud) {
  erk_user* u = ud;
  hz_error_weights(u->m, u->o, N_VGetArrayPointer(y), N_VGetArrayPointer(w));
  return 0;
}

static void collect_stats(void* mem, hz_stats* st) {
  long v;
  sunrealtype h;
  ERKStepGetNumSteps(mem, &v), st->steps = v;
  ERKStepGetNumRhsEvals(mem, &v), st->rhs_evals = v;
  ERKStepGetNumErrTestFails(mem, &v), st->err_test_fails = v;
  ERKStepGetLastStep(mem, &h), st->last_step = h;
}

int hz_run_erk(const hz_model* m, hz_data* d, const hz_options* o, hz_sampler* s, hz_error* err) {
  if (m->ncon) return hzu_error(err, HZ_ERR_INPUT, "the explicit solver takes no algebraic constraints: use --solver ida");
  SUNContext ctx = NULL;
  N_Vector y = NULL, ele = NULL, w = NULL;
  void* mem = NULL;
  erk_user u = {m, d, o};
  int rc = 0, n = m->nstate;
  if (HZ_SUNCONTEXT_CREATE(&ctx)) return hzu_error(err, HZ_ERR_MEMORY, "SUNContext_Create failed");
  y = N_VNew_Serial(n, ctx);
  ele = N_VNew_Serial(n, ctx);
  w = N_VNew_Serial(n, ctx);
  if (!y || !ele || !w) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  memcpy(N_VGetArrayPointer(y), d->y, (size_t)n * sizeof(double));
  mem = ERKStepCreate(rhs, 0.0, y, ctx);
  if (!mem || ERKStepSetUserData(mem, &u) || ERKStepWFtolerances(mem, ewt) ||
      ERKStepSetTableNum(mem, ARKODE_VERNER_8_5_6) || ERKStepSetMaxNumSteps(mem, o->max_steps) ||
      ERKStepSetStopTime(mem, o->settle + o->t_end)) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "ARKODE (ERK) set-up failed");
    goto done;
  }
#if SUNDIALS_VERSION_MAJOR < 7
  ERKStepSetErrHandlerFn(mem, hz_sundials_quiet, NULL);
#else
  SUNContext_ClearErrHandlers(ctx);
#endif
  long ns = hz_sample_count(o), nsettle = (long)ceil(o->settle * o->fs - 1e-9);
  double t = 0.0, last_wall = 0.0;
  for (long k = -nsettle; k < ns; k++) {
    double tk = k < 0 ? o->settle + (double)k / o->fs : hz_sample_time(o, k);
    if (tk < 0) tk = 0;
    if (tk > t) {
      int flag = ERKStepEvolve(mem, tk, y, &t, ARK_NORMAL);
      if (flag < 0) {
        collect_stats(mem, &d->stats);
        ERKStepGetEstLocalErrors(mem, ele);
        ERKStepGetErrWeights(mem, w);
        ERKStepGetCurrentTime(mem, &t);
        hz_explain_failure(m, d, "ARKODE (ERK)", flag, t, N_VGetArrayPointer(ele), N_VGetArrayPointer(w), err);
        rc = HZ_ERR_SOLVER;
        break;
      }
    }
    if (k >= 0 && hz_sampler_take(s, tk, N_VGetArrayPointer(y))) {
      rc = d->fail.set ? (hz_explain_failure(m, d, "ARKODE (ERK)", 0, tk, NULL, NULL, err), HZ_ERR_SOLVER)
                       : hzu_error(err, HZ_ERR_IO, "the sample callback stopped the run");
      break;
    }
    hz_progress(o, tk, &last_wall);
  }
  hz_progress_end(o);
  if (!rc) collect_stats(mem, &d->stats);
  memcpy(d->y, N_VGetArrayPointer(y), (size_t)n * sizeof(double));
done:
  if (mem) ERKStepFree(&mem);
  if (y) N_VDestroy(y);
  if (ele) N_VDestroy(ele);
  if (w) N_VDestroy(w);
  SUNContext_Free(&ctx);
  return rc;
}
