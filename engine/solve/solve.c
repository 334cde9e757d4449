/*
 * solve.c — the run: option checks, the output loop every integrator shares, sampling and
 * failure reports.  The integrator comes from the table (integrators.c) and is driven through an
 * hz_stepper; no integrator calls back into this file.
 *
 * Sampling.  Output is taken at t = settle + k/fs by the integrator's own interpolation (CV_NORMAL
 * / IDA_NORMAL); the step is never capped for output.  Accelerations come from the right-hand side
 * at the sampled state.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hertz_linear.h"
#include "api_check.h"
#include "internal.h"

/* re-initialisations at one failure (hz_options.restarts), and in one run */
enum { HZ_RESTARTS = 3, HZ_MAX_RECOVERIES = 200 };

void hz_options_default(hz_options* o, const hz_model* m) {
  hz_api_check(o != NULL, "options to fill");
  memset(o, 0, sizeof *o);
  o->solver = HZ_CVODE;
  o->linsol = HZ_KLU;
  o->rtol = 1e-6;
  o->t_end = (m && m->t_end > 0) ? m->t_end : 1.0;
  o->settle = (m && m->settle > 0) ? m->settle : 0.0;
  o->fs = (m && m->fs > 0) ? m->fs : 10000.0;
  o->max_steps = 20000;
  o->start = m ? m->start : HZ_START_INITIAL;
  o->restarts = HZ_RESTARTS;
}

typedef struct sampler {
  const hz_model* m;
  hz_data* d;
  hz_sample_fn fn;
  void* user;
  double* chan; /* (nchan) */
  long nsamples;
} sampler;

/* One sample at (t, y); returns 0 or non-zero to stop. */
static int sampler_take(sampler* s, double t, const double* y) {
  const hz_model* m = s->m;
  if (hz_channels(m, s->d, t, y, s->chan)) return -1;
  for (int k = 0; k < m->nchan; k++)
    if (!isfinite(s->chan[k]) && m->chan_kind[k] == HZ_CHAN_ELEMENT) {
      /* the element whose output block holds the channel (bodies compile first, so the blocks
       * are not in element order) */
      int e = 0, o = m->chan_index[k];
      while (e + 1 < m->nelem && !(m->elem_outadr[e] <= o && o < m->elem_outadr[e] + m->elem_outnum[e]))
        e++;
      char msg[256];
      snprintf(msg, sizeof msg, "element '%s' (%s, %s): output '%s' is %g at t = %.9g s",
               m->elem_name[e], m->elem_type[e]->name, m->elem_src[e],
               m->out_name[m->chan_index[k]], s->chan[k], t);
      hz_warn_count(s->d->warning, HZ_WARN_OUTPUT_NONFINITE, t, e, msg);
    }
  for (int j = 0; j < m->ndof; j++) s->d->vmean[j] += y[m->ndof + j];
  s->nsamples++;
  return s->fn ? s->fn(s->user, t, s->chan, m->nchan) : 0;
}

/* Number of samples and the time of sample k: t = settle + k / fs. */
static long sample_count(const hz_options* o) {
  long n = 0; /* bounded by hz_options_check; 0 for options it rejects */
  return hzu_count(o->t_end * o->fs, 1L << 53, &n) ? 0 : n;
}
static double sample_time(const hz_options* o, long k) { return o->settle + (double)k / o->fs; }

void hz_explain_failure(const hz_model* m, hz_data* d, const char* solver, int flag, double t,
                        const double* ele, const double* ewt, hz_error* err) {
  char sn[128];
  if (d->fail.set) {
    if (d->fail.elem >= 0)
      hzu_error(err, HZ_ERR_SOLVER,
                "%s failed at t = %.9g s: element '%s' (%s, %s) produced a %s on %s", solver,
                d->fail.t, m->elem_name[d->fail.elem], m->elem_type[d->fail.elem]->name,
                m->elem_src[d->fail.elem], d->fail.what,
                hz_state_name(m, d->fail.state, sn, sizeof sn));
    else
      hzu_error(err, HZ_ERR_SOLVER, "%s failed at t = %.9g s: %s in %s (the solution blew up)",
                solver, d->fail.t, d->fail.what, hz_state_name(m, d->fail.state, sn, sizeof sn));
    return;
  }
  int worst = -1;
  double big = -1.0;
  if (ele && ewt)
    for (int i = 0; i < m->nstate; i++) {
      double e = fabs(ele[i] * ewt[i]);
      if (isnan(e)) {
        worst = i;
        break;
      }
      if (e > big) {
        big = e;
        worst = i;
      }
    }
  /* the flags CVODE, IDA and ARKODE share: CV_TOO_MUCH_WORK, CV_TOO_MUCH_ACC, CV_ERR_FAILURE,
   * CV_CONV_FAILURE (and the IDA_ / ARK_ equivalents, same values) */
  const char* why = "the integrator failed";
  switch (flag) {
    case -1: why = "too much work (raise max_steps, or the model is too stiff or blew up)"; break;
    case -2: why = "the requested accuracy could not be reached"; break;
    case -3: why = "repeated error-test failures (a discontinuity or a blow-up)"; break;
    case -4: why = "the Newton iteration did not converge"; break;
    default: break;
  }
  if (worst >= 0) {
    int dof = worst < 2 * m->ndof ? worst % m->ndof : -1;
    int owner = dof >= 0 ? m->dof_elem[dof]
                : worst < m->lamadr ? m->z_elem[worst - m->zadr] : -1;
    hzu_error(err, HZ_ERR_SOLVER, "%s failed at t = %.9g s (flag %d): %s; largest local error in %s%s%s%s",
              solver, t, flag, why, hz_state_name(m, worst, sn, sizeof sn),
              owner >= 0 ? (dof >= 0 ? " (body '" : " (element '") : "",
              owner >= 0 ? m->elem_name[owner] : "", owner >= 0 ? "')" : "");
  } else {
    hzu_error(err, HZ_ERR_SOLVER, "%s failed at t = %.9g s (flag %d): %s", solver, t, flag, why);
  }
}

void hz_stats_add(hz_stats* a, const hz_stats* b) {
  a->steps += b->steps;
  a->rhs_evals += b->rhs_evals;
  a->jac_evals += b->jac_evals;
  a->lin_setups += b->lin_setups;
  a->lin_solves += b->lin_solves;
  a->err_test_fails += b->err_test_fails;
  a->nonlin_iters += b->nonlin_iters;
  a->nonlin_conv_fails += b->nonlin_conv_fails;
}

/* Recovery from a failed step.  An error-test failure (flag -3: the step cannot be made small
 * enough within the integrator's budget of failures, as at a jump of a force) or a convergence
 * failure (-4) leaves the integrator at its last good time with a history that no longer fits
 * the solution.  The run then goes on from there with the history dropped: re-initialised at
 * order 1 with a first step 10^-3, 10^-6, 10^-9 times the last good step (o->restarts times at
 * one failure, 3 by default), and when CVODE still cannot pass, IDA takes over from the same
 * time and state for the rest of the run.  Other failures (too much work, a non-finite force)
 * are reported as they are.  Everything depends on the run alone, so the same inputs recover the
 * same way and give bit-identical output; hz_stats records what was done. */
typedef struct recovery {
  int tries;           /* restarts at the latest failure */
  double t_fail;       /* time of the latest failure */
  const char* label;   /* of the integrator running now */
  hz_stats done;       /* the counters of the integrator handed over from */
  char what[192];      /* for the final message */
} recovery;

static void run_stats(const hz_stepper* st, const recovery* r, hz_data* d, int* bad) {
  hz_stats s = d->stats;
  int f = st->stats(st->self, &s);
  if (bad) *bad = f;
  hz_stats_add(&s, &r->done);
  d->stats = s;
}

/* 0 when the run can go on (st re-initialised, or replaced by IDA), non-zero when not. */
static int recover(const hz_model* m, hz_data* d, const hz_options* o, hz_stepper* st,
                   recovery* r, int flag, double t, const double* y, double tout) {
  if (flag != -3 && flag != -4) return -1; /* CV_ERR_FAILURE, CV_CONV_FAILURE (IDA_ alike) */
  if (o->restarts < 0) return -1;
  if (!st->restart || d->fail.set || d->stats.recoveries >= HZ_MAX_RECOVERIES || !isfinite(t))
    return -1;
  for (int i = 0; i < m->nstate; i++)
    if (!isfinite(y[i])) return -1;
  if (t > r->t_fail) r->tries = 0; /* it got past the previous one */
  r->t_fail = t;
  hz_stats now = {0};
  (void)st->stats(st->self, &now); /* last_step 0 if unread: the interval to tout instead */
  double h = fabs(now.last_step) > 0 ? fabs(now.last_step) : tout - t;
  double floor_h = 16.0 * 2.220446049250313e-16 * fmax(fabs(t), 1.0);
  if (!d->stats.recoveries) d->stats.recovery_t = t;
  if (r->tries < o->restarts) {
    r->tries++;
    double h0 = fmax(h * pow(1e-3, r->tries), floor_h);
    if (st->restart(st->self, t, y, h0)) return -1;
    d->stats.recoveries++;
    snprintf(r->what, sizeof r->what, "%ld recover%s from t = %.9g s (%s restarts)",
             d->stats.recoveries, d->stats.recoveries == 1 ? "y" : "ies", d->stats.recovery_t,
             r->label);
    return 0;
  }
  const hz_integrator* ida = hz_integrator_of(HZ_IDA);
  if (d->stats.fallback || o->solver != HZ_CVODE || !ida) return -1;
  /* IDA opens on d->y at t = 0, then starts again at (t, y) */
  hz_stepper next;
  memset(&next, 0, sizeof next);
  hz_error e = {0};
  memcpy(d->y, y, (size_t)m->nstate * sizeof *d->y);
  if (ida->open(m, d, o, &next, &e)) {
    memset(&d->fail, 0, sizeof d->fail); /* the failure reported stays CVODE's */
    return -1;
  }
  if (!next.restart || next.restart(next.self, t, d->y, fmax(h * 1e-3, floor_h))) {
    if (next.close) next.close(next.self);
    return -1;
  }
  hz_stats old = {0};
  (void)st->stats(st->self, &old);
  hz_stats_add(&r->done, &old);
  st->close(st->self);
  *st = next;
  r->tries = 0;
  r->label = ida->label;
  d->stats.recoveries++;
  d->stats.fallback = 1;
  d->stats.fallback_t = t;
  snprintf(r->what, sizeof r->what,
           "%ld recoveries from t = %.9g s (CVODE restarts, then IDA from t = %.9g s)",
           d->stats.recoveries, d->stats.recovery_t, t);
  return 0;
}

static void progress(const hz_options* o, double t, double* last_wall) {
  if (!o->on_progress) return;
  double now = hzu_wall_seconds();
  if (now - *last_wall < 0.25) return;
  *last_wall = now;
  o->on_progress(o->on_progress_user, t, o->settle + o->t_end, 0);
}

/* The output loop: settle in output-interval chunks (so max_steps means the same recorded or
 * not), then one sample per 1/fs through the integrator's interpolation. */
static int integrate(const hz_model* m, hz_data* d, const hz_options* o, const char* label,
                     sampler* s, hz_stepper* st, hz_error* err) {
  recovery r = {0, -HUGE_VAL, label, {0}, ""};
  long ns = sample_count(o), nsettle = 0;
  if (hzu_to_long(ceil(o->settle * o->fs - 1e-9), 0, 1L << 53, &nsettle)) nsettle = 0;
  double t = 0.0, last_wall = hzu_wall_seconds(); /* first progress call after 0.25 s */
  int rc = 0;
  for (long k = -nsettle; k < ns; k++) {
    double tk = k < 0 ? o->settle + (double)k / o->fs : sample_time(o, k);
    if (tk < 0) tk = 0;
    if (tk > t) {
      int flag = st->advance(st->self, tk, &t);
      while (flag < 0) {
        const double *ele = NULL, *w = NULL;
        st->failure(st->self, &t, &ele, &w);
        if (!recover(m, d, o, st, &r, flag, t, st->state(st->self), tk)) {
          flag = st->advance(st->self, tk, &t);
          continue;
        }
        st->failure(st->self, &t, &ele, &w); /* the vectors of the integrator that failed last */
        run_stats(st, &r, d, NULL); /* best effort: the failure is what is reported */
        hz_explain_failure(m, d, r.label, flag, t, ele, w, err);
        if (d->stats.recoveries) {
          size_t n = strlen(err->msg);
          snprintf(err->msg + n, sizeof err->msg - n, ", after %s", r.what);
        }
        rc = HZ_ERR_SOLVER;
        break;
      }
      if (rc) break;
    }
    if (k >= 0 && sampler_take(s, tk, st->state(st->self))) {
      rc = d->fail.set ? (hz_explain_failure(m, d, label, 0, tk, NULL, NULL, err), HZ_ERR_SOLVER)
                       : hzu_error(err, HZ_ERR_IO, "the sample callback stopped the run");
      break;
    }
    progress(o, tk, &last_wall);
  }
  if (o->on_progress) o->on_progress(o->on_progress_user, t, o->settle + o->t_end, 1);
  int bad = 0;
  if (!rc) run_stats(st, &r, d, &bad);
  if (bad)
    rc = hzu_error(err, HZ_ERR_SOLVER, "%s: the integrator's statistics could not be read",
                   r.label);
  memcpy(d->y, st->state(st->self), (size_t)m->nstate * sizeof(double));
  return rc;
}

/* Options come from the command line, sidecars and sweep files: each value is checked, and the
 * work a run asks for is bounded by an estimate of the memory its output takes
 * (HERTZ_MAX_OUTPUT_MB) before anything is allocated or written. */
int hz_options_check(const hz_model* m, const hz_options* o, hz_error* err) {
  hz_api_check(o != NULL, "options (hz_options_default)");
  const hz_integrator* in = hz_integrator_of(o->solver);
  if (!in)
    return hzu_error(err, HZ_ERR_INPUT, "no integrator %d (there are: %s)", (int)o->solver,
                     hz_solver_names());
  if ((in->flags & HZ_SOLVER_LINSOL) && hz_linsol_name(o->linsol) == NULL)
    return hzu_error(err, HZ_ERR_INPUT, "no linear solver %d (there are: %s)", (int)o->linsol,
                     hz_linsol_names());
  if (!(o->rtol > 0 && o->rtol < 1))
    return hzu_error(err, HZ_ERR_INPUT, "rtol must be in (0, 1), got %g", o->rtol);
  if (!(o->fs > 0) || !isfinite(o->fs))
    return hzu_error(err, HZ_ERR_INPUT, "fs must be > 0 Hz, got %g", o->fs);
  if (!(o->t_end > 0) || !isfinite(o->t_end))
    return hzu_error(err, HZ_ERR_INPUT, "t_end must be > 0 s, got %g", o->t_end);
  if (!(o->settle >= 0) || !isfinite(o->settle))
    return hzu_error(err, HZ_ERR_INPUT, "settle must be >= 0 s, got %g", o->settle);
  if (o->max_steps < 1)
    return hzu_error(err, HZ_ERR_INPUT, "max_steps must be >= 1, got %ld", o->max_steps);
  int nchan = m ? m->nchan : 1;
  long mb = hzu_limit(HZU_LIM_OUTPUT_MB);
  double per = 8.0 * (nchan + 1.0), max_samples = (double)mb * 1048576.0 / per;
  double ns = floor(o->t_end * o->fs + 0.5), nsettle = ceil(o->settle * o->fs - 1e-9);
  if (ns > max_samples)
    return hzu_error(err, HZ_ERR_INPUT,
                     "t_end %g s at fs %g Hz asks for %.4g samples of %d channels (%.4g MiB), above "
                     "the limit of %ld MiB (raise it with %s)", o->t_end, o->fs, ns, nchan,
                     ns * per / 1048576.0, mb, hzu_limit_env(HZU_LIM_OUTPUT_MB));
  if (nsettle > max_samples) /* settling takes one integrator call per output interval */
    return hzu_error(err, HZ_ERR_INPUT,
                     "settle %g s at fs %g Hz is %.4g output intervals, above the limit of %.4g that "
                     "%s=%ld sets", o->settle, o->fs, nsettle, floor(max_samples),
                     hzu_limit_env(HZU_LIM_OUTPUT_MB), mb);
  if (ns < 1)
    return hzu_error(err, HZ_ERR_INPUT, "t_end %g s at fs %g Hz gives no sample (t_end * fs < 0.5)",
                     o->t_end, o->fs);
  if (m && (in->flags & HZ_SOLVER_LINSOL) &&
      (o->linsol == HZ_DENSE || o->linsol == HZ_LAPACK || o->fd_jacobian)) {
    double bytes = 8.0 * (double)m->nstate * (double)m->nstate;
    long dmb = hzu_limit(HZU_LIM_DENSE_MB);
    if (bytes > (double)dmb * 1048576.0)
      return hzu_error(err, HZ_ERR_INPUT, "a dense Jacobian of %d states needs %.4g MiB, above the "
                       "limit of %ld MiB (use linsol klu, or raise it with %s)", m->nstate,
                       bytes / 1048576.0, dmb, hzu_limit_env(HZU_LIM_DENSE_MB));
  }
  return 0;
}

/* Each element's verdict on the whole run (hze_type.after_run), counted as run-time warnings. */
static void after_run(const hz_model* m, hz_data* d, double t) {
  for (int e = 0; e < m->nelem; e++) {
    const hze_type* ty = m->elem_type[e];
    char what[400], line[512];
    if (!ty->after_run || !ty->after_run(m->elem_impl[e], m->nwork ? d->work + m->elem_workadr[e] : NULL, what,
                                         (int)sizeof what))
      continue;
    snprintf(line, sizeof line, "%s: element '%s' (%s): %s", m->elem_src[e], m->elem_name[e], ty->name, what);
    hz_warn_count(d->warning, HZ_WARN_ELEMENT_RUN, t, e, line);
  }
}

int hz_run(const hz_model* m, hz_data* d, const hz_options* o, hz_sample_fn fn, void* user,
           hz_error* err) {
  hz_api_check(m && d && d->m == m, "a model and a data made for it (hz_data_new(m))");
  hz_api_check(o != NULL, "options (hz_options_default)");
  if (hz_options_check(m, o, err)) return HZ_ERR_INPUT;
  const hz_integrator* in = hz_integrator_of(o->solver);
  if (m->ncon && !(in->flags & HZ_SOLVER_CONSTRAINTS)) {
    int e = 0;
    while (e < m->nelem && !m->elem_connum[e]) e++;
    const char* alt = "?";
    for (int i = hz_solver_count() - 1; i >= 0; i--)
      if (hz_solver_flags((hz_solver)i) & HZ_SOLVER_CONSTRAINTS) alt = hz_solver_name((hz_solver)i);
    return hzu_error(err, HZ_ERR_INPUT,
                     "the model has %d algebraic constraint(s) (element '%s'): use solver %s",
                     m->ncon, m->elem_name[e], alt);
  }
  memset(&d->stats, 0, sizeof d->stats);
  memset(&d->fail, 0, sizeof d->fail);
  memset(d->warning, 0, sizeof d->warning);
  memset(d->vmean, 0, (size_t)m->ndof * sizeof *d->vmean);
  sampler s = {m, d, fn, user, NULL, 0};
  s.chan = calloc((size_t)(m->nchan ? m->nchan : 1), sizeof *s.chan);
  if (!s.chan) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  hz_initial_state(m, d->y);
  hz_tolerances(m, o, d);
  double t0 = hzu_wall_seconds();
  int rc = 0;
  if (o->y0) {
    memcpy(d->y, o->y0, (size_t)m->nstate * sizeof *d->y);
  } else if (o->start == HZ_START_STATIC) { /* begin at the operating point (physics.md 14.2) */
    hz_static_options so;
    hz_static_options_default(&so);
    rc = hz_static_solve(m, d, &so, d->y, NULL, err);
  }
  if (!rc) rc = hz_consistent_multipliers(m, d, 0.0, d->y, err);
  d->stats.start_s = hzu_wall_seconds() - t0;
  hz_stepper st;
  memset(&st, 0, sizeof st);
  if (!rc) {
    rc = in->open(m, d, o, &st, err);
    if (rc && d->fail.set) hz_explain_failure(m, d, in->label, 0, 0.0, NULL, NULL, err);
  }
  if (!rc) rc = integrate(m, d, o, in->label, &s, &st, err);
  if (st.close) st.close(st.self);
  d->stats.wall_s = hzu_wall_seconds() - t0;
  d->stats.samples = s.nsamples;
  if (s.nsamples)
    for (int j = 0; j < m->ndof; j++) d->vmean[j] /= (double)s.nsamples;
  if (!rc) after_run(m, d, o->settle + o->t_end);
  free(s.chan);
  return rc;
}
