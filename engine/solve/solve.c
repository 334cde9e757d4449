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
#include "internal.h"

void hz_options_default(hz_options* o, const hz_model* m) {
  memset(o, 0, sizeof *o);
  o->solver = HZ_CVODE;
  o->linsol = HZ_KLU;
  o->rtol = 1e-6;
  o->t_end = (m && m->t_end > 0) ? m->t_end : 1.0;
  o->settle = (m && m->settle > 0) ? m->settle : 0.0;
  o->fs = (m && m->fs > 0) ? m->fs : 10000.0;
  o->max_steps = 20000;
  o->start = m ? m->start : HZ_START_INITIAL;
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
      int e = 0;
      while (e + 1 < m->nelem && m->elem_outadr[e + 1] <= m->chan_index[k]) e++;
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
                     sampler* s, const hz_stepper* st, hz_error* err) {
  long ns = sample_count(o), nsettle = 0;
  if (hzu_to_long(ceil(o->settle * o->fs - 1e-9), 0, 1L << 53, &nsettle)) nsettle = 0;
  double t = 0.0, last_wall = hzu_wall_seconds(); /* first progress call after 0.25 s */
  int rc = 0;
  for (long k = -nsettle; k < ns; k++) {
    double tk = k < 0 ? o->settle + (double)k / o->fs : sample_time(o, k);
    if (tk < 0) tk = 0;
    if (tk > t) {
      int flag = st->advance(st->self, tk, &t);
      if (flag < 0) {
        const double *ele = NULL, *w = NULL;
        st->stats(st->self, &d->stats); /* best effort: the failure is what is reported */
        st->failure(st->self, &t, &ele, &w);
        hz_explain_failure(m, d, label, flag, t, ele, w, err);
        rc = HZ_ERR_SOLVER;
        break;
      }
    }
    if (k >= 0 && sampler_take(s, tk, st->state(st->self))) {
      rc = d->fail.set ? (hz_explain_failure(m, d, label, 0, tk, NULL, NULL, err), HZ_ERR_SOLVER)
                       : hzu_error(err, HZ_ERR_IO, "the sample callback stopped the run");
      break;
    }
    progress(o, tk, &last_wall);
  }
  if (o->on_progress) o->on_progress(o->on_progress_user, t, o->settle + o->t_end, 1);
  if (!rc && st->stats(st->self, &d->stats))
    rc = hzu_error(err, HZ_ERR_SOLVER, "%s: the integrator's statistics could not be read", label);
  memcpy(d->y, st->state(st->self), (size_t)m->nstate * sizeof(double));
  return rc;
}

/* Options come from the command line, sidecars and sweep files: each value is checked, and the
 * work a run asks for is bounded by an estimate of the memory its output takes
 * (HERTZ_MAX_OUTPUT_MB) before anything is allocated or written. */
int hz_options_check(const hz_model* m, const hz_options* o, hz_error* err) {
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
