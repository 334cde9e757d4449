/*
 * solve_erk.c — an explicit Runge-Kutta integrator (SUNDIALS ARKODE ERKStep, Verner 6(5)), for
 * comparison with the implicit BDF solvers.  This model class's fastest dynamics are oscillatory
 * and lightly damped (mesh and contact modes at ~10 kHz), so accuracy rather than stability may
 * set the step: measure, don't assume (bench/).  No Jacobian, no linear solver; unconstrained
 * models only (the table's flags say so, and hz_run checks them).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include "internal.h"
#include "solve_sundials.h"
#include "sundials_compat.h"

typedef hz_sun_user erk_user;

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
  erk_user* u = ud;
  return hz_rhs(u->m, u->d, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? -1 : 0;
}

static int collect_stats(void* mem, hz_stats* st) {
  long v = 0;
  sunrealtype h = 0;
  int f = 0;
  f |= ERKStepGetNumSteps(mem, &v), st->steps = v;
  f |= ERKStepGetNumRhsEvals(mem, &v), st->rhs_evals = v;
  f |= ERKStepGetNumErrTestFails(mem, &v), st->err_test_fails = v;
  f |= ERKStepGetLastStep(mem, &h), st->last_step = h;
  return f;
}

static void last_step(void* mem, long* nst, double* t, double* h, int* q, long* netf) {
  *q = 6; /* ARKODE_VERNER_8_5_6: 8 stages, propagated with the 6th-order weights */
  if (ERKStepGetNumSteps(mem, nst) || ERKStepGetCurrentTime(mem, t) ||
      ERKStepGetLastStep(mem, h) || ERKStepGetNumErrTestFails(mem, netf))
    *nst = 0;
}

typedef struct erk_step {
  erk_user u;
  SUNContext ctx;
  N_Vector y, ele, w;
  void* mem;
} erk_step;

static int advance(void* self, double tout, double* t) {
  erk_step* c = self;
  return ERKStepEvolve(c->mem, tout, c->y, t, ARK_NORMAL);
}
static const double* state(void* self) { return N_VGetArrayPointer(((erk_step*)self)->y); }
static int stats(void* self, hz_stats* st) { return collect_stats(((erk_step*)self)->mem, st); }
static void failure(void* self, double* t, const double** ele, const double** w) {
  erk_step* c = self;
  int f = ERKStepGetEstLocalErrors(c->mem, c->ele);
  f = f ? f : ERKStepGetErrWeights(c->mem, c->w);
  if (ERKStepGetCurrentTime(c->mem, t)) *t = NAN;
  *ele = f ? NULL : N_VGetArrayPointer(c->ele);
  *w = f ? NULL : N_VGetArrayPointer(c->w);
}
static void close_step(void* self) {
  erk_step* c = self;
  if (!c) return;
  if (c->mem) ERKStepFree(&c->mem);
  if (c->y) N_VDestroy(c->y);
  if (c->ele) N_VDestroy(c->ele);
  if (c->w) N_VDestroy(c->w);
  if (c->ctx) (void)SUNContext_Free(&c->ctx); /* clean-up: nothing to do if it fails */
  free(c);
}

static int open_erk(const hz_model* m, hz_data* d, const hz_options* o, hz_stepper* st,
                    hz_error* err) {
  erk_step* c = calloc(1, sizeof *c);
  if (!c) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  c->u = (erk_user){.m = m, .d = d, .o = o, .last_step = last_step};
  int rc = 0, n = m->nstate;
  if (HZ_SUNCONTEXT_CREATE(&c->ctx)) {
    c->ctx = NULL;
    rc = hzu_error(err, HZ_ERR_MEMORY, "SUNContext_Create failed");
    goto fail;
  }
  c->y = N_VNew_Serial(n, c->ctx);
  c->ele = N_VNew_Serial(n, c->ctx);
  c->w = N_VNew_Serial(n, c->ctx);
  if (!c->y || !c->ele || !c->w) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto fail;
  }
  hz_sun_small_vector_ops(c->y); /* the template every internal vector is cloned from */
  memcpy(N_VGetArrayPointer(c->y), d->y, (size_t)n * sizeof(double));
  c->mem = ERKStepCreate(rhs, 0.0, c->y, c->ctx);
  c->u.mem = c->mem;
  if (!c->mem || ERKStepSetUserData(c->mem, &c->u) || ERKStepWFtolerances(c->mem, hz_sun_ewt) ||
      ERKStepSetTableNum(c->mem, ARKODE_VERNER_8_5_6) ||
      ERKStepSetMaxNumSteps(c->mem, o->max_steps) ||
      ERKStepSetStopTime(c->mem, o->settle + o->t_end) || HZ_SILENCE_ERK(c->mem, c->ctx)) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "ARKODE (ERK) set-up failed");
    goto fail;
  }
  *st = (hz_stepper){c, advance, state, stats, failure, close_step, NULL};
  return 0;
fail:
  close_step(c);
  return rc;
}

const hz_integrator hz_integrator_erk = {"erk", "ARKODE (ERK)", 0u, open_erk};
