/*
 * data.c — per-run data and the assembly of forces and Jacobians.
 *
 * Everything the right-hand side touches is allocated in hz_data_new; hz_rhs and the Jacobian
 * routines only gather local states, call the element hooks and scatter through the slots the
 * compiler stored.  A non-finite force is caught at the element that produced it, so a blow-up is
 * reported with the element, the DOF and the time instead of surfacing later as a solver error.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api_check.h"
#include "internal.h"

hz_data* hz_data_new(const hz_model* m, hz_error* err) {
  hz_api_check(m != NULL, "a compiled model (hz_compile)");
  hz_data* d = calloc(1, sizeof *d);
  if (!d) {
    hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    return NULL;
  }
  d->m = m;
  size_t nl = (size_t)(m->maxlocal ? m->maxlocal : 1), nc = (size_t)(m->maxcon ? m->maxcon : 1);
  d->f = calloc((size_t)m->ndof, sizeof(double));
  d->lq = calloc(nl, sizeof(double));
  d->lv = calloc(nl, sizeof(double));
  d->lf = calloc(nl, sizeof(double));
  d->lg = calloc(nc, sizeof(double));
  d->jq = calloc(nl * nl, sizeof(double));
  d->jv = calloc(nl * nl, sizeof(double));
  d->jl = calloc(nl * nc, sizeof(double));
  d->jgq = calloc(nl * nc, sizeof(double));
  d->jgv = calloc(nl * nc, sizeof(double));
  d->work = calloc((size_t)(m->nwork ? m->nwork : 1), sizeof(double));
  d->g = calloc((size_t)(m->ncon ? m->ncon : 1), sizeof(double));
  d->ydot = calloc((size_t)m->nstate, sizeof(double));
  d->y = calloc((size_t)m->nstate, sizeof(double));
  d->vmean = calloc((size_t)m->ndof, sizeof(double));
  d->eout = calloc((size_t)(m->nout ? m->nout : 1), sizeof(double));
  d->tol_rel = calloc((size_t)m->nstate, sizeof(double));
  d->tol_abs = calloc((size_t)m->nstate, sizeof(double));
  size_t nz = (size_t)(m->maxzstate ? m->maxzstate : 1);
  d->zd = calloc((size_t)(m->nzstate ? m->nzstate : 1), sizeof(double));
  d->jfz = calloc(nl * nz, sizeof(double));
  d->jzq = calloc(nl * nz, sizeof(double));
  d->jzv = calloc(nl * nz, sizeof(double));
  d->jzz = calloc(nz * nz, sizeof(double));
  if (!d->tol_rel || !d->tol_abs || !d->f || !d->lq || !d->lv || !d->lf || !d->lg || !d->jq ||
      !d->jv || !d->jl || !d->jgq || !d->jgv || !d->work || !d->g || !d->ydot || !d->y ||
      !d->vmean || !d->eout || !d->zd || !d->jfz || !d->jzq || !d->jzv || !d->jzz) {
    hz_data_free(d);
    hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    return NULL;
  }
  hz_initial_state(m, d->y);
  return d;
}

void hz_data_free(hz_data* d) {
  if (!d) return;
  double* arrays[] = {d->f,     d->lq,   d->lv,  d->lf,      d->lg,      d->jq,   d->jv,
                      d->jl,    d->jgq,  d->jgv, d->work,    d->g,       d->ydot, d->y,
                      d->vmean, d->eout, d->zd,  d->tol_rel, d->tol_abs, d->jfz,  d->jzq,
                      d->jzv,   d->jzz};
  for (size_t k = 0; k < sizeof arrays / sizeof *arrays; k++) free(arrays[k]);
  free(d);
}

const hz_stats* hz_data_stats(const hz_data* d) {
  hz_api_check(d != NULL, "a data (hz_data_new)");
  return &d->stats;
}
const double* hz_data_mean_velocity(const hz_data* d) {
  hz_api_check(d != NULL, "a data (hz_data_new)");
  return d->vmean;
}
const double* hz_data_state(const hz_data* d) {
  hz_api_check(d != NULL, "a data (hz_data_new)");
  return d->y;
}

void hz_initial_state(const hz_model* m, double* y) {
  hz_api_check(m && y, "a model and a state of m->nstate values");
  memcpy(y, m->q0, (size_t)m->ndof * sizeof *y);
  memcpy(y + m->ndof, m->v0, (size_t)m->ndof * sizeof *y);
  for (int k = 0; k < m->nzstate; k++) y[m->zadr + k] = m->z0[k];
  for (int k = 0; k < m->ncon; k++) y[m->lamadr + k] = 0.0;
}

void hz_gather(const hz_model* m, hz_data* d, int i, double t, const double* y, hze_eval* ev) {
  int adr = m->elem_locadr[i], nl = m->elem_locnum[i], nd = m->ndof;
  for (int a = 0; a < nl; a++) {
    int j = m->loc_dof[adr + a];
    d->lq[a] = y[j];
    d->lv[a] = y[nd + j];
  }
  ev->t = t;
  ev->q = d->lq;
  ev->v = d->lv;
  ev->lambda = m->elem_connum[i] ? y + m->lamadr + m->elem_conadr[i] : NULL;
  ev->work = m->nwork ? d->work + m->elem_workadr[i] : NULL;
  ev->z = m->elem_znum[i] ? y + m->zadr + m->elem_zadr[i] : NULL;
}

static void record_failure(const hz_model* m, hz_data* d, double t, int elem, int state,
                           const char* what) {
  if (d->fail.set) return;
  d->fail.set = 1;
  d->fail.t = t;
  d->fail.elem = elem;
  d->fail.state = state;
  snprintf(d->fail.what, sizeof d->fail.what, "%s", what);
  (void)m;
}

/* z' of element i's states into d->zd; -1 with d->fail set on a non-finite rate */
static int element_rates(const hz_model* m, hz_data* d, int i, const hze_eval* ev, double t) {
  int za = m->elem_zadr[i], nz = m->elem_znum[i];
  double* zd = d->zd + za;
  memset(zd, 0, (size_t)nz * sizeof *zd);
  m->elem_type[i]->rates(m->elem_impl[i], ev, zd);
  for (int k = 0; k < nz; k++)
    if (!isfinite(zd[k])) {
      record_failure(m, d, t, i, m->zadr + za + k, "non-finite rate");
      return -1;
    }
  return 0;
}

int hz_assemble_forces(const hz_model* m, hz_data* d, double t, const double* y) {
  memset(d->f, 0, (size_t)m->ndof * sizeof *d->f);
  if (m->ncon) memset(d->g, 0, (size_t)m->ncon * sizeof *d->g);
  for (int i = 0; i < m->nelem; i++) {
    const hze_type* ty = m->elem_type[i];
    if (!ty->forces && !m->elem_znum[i]) continue;
    int adr = m->elem_locadr[i], nl = m->elem_locnum[i], nk = m->elem_connum[i];
    hze_eval ev;
    hz_gather(m, d, i, t, y, &ev);
    if (m->elem_znum[i] && element_rates(m, d, i, &ev, t)) return -1;
    if (!ty->forces) continue;
    memset(d->lf, 0, (size_t)nl * sizeof *d->lf);
    ty->forces(m->elem_impl[i], &ev, d->lf, nk ? d->g + m->elem_conadr[i] : NULL);
    for (int a = 0; a < nl; a++) {
      if (!m->loc_forced[adr + a]) continue;
      if (!isfinite(d->lf[a])) {
        record_failure(m, d, t, i, m->ndof + m->loc_dof[adr + a], "non-finite force");
        return -1;
      }
      d->f[m->loc_dof[adr + a]] += d->lf[a];
    }
    /* constraint forces G^T lambda are the element's job: it reads ev.lambda */
  }
  return 0;
}

int hz_rhs(const hz_model* m, hz_data* d, double t, const double* y, double* ydot) {
  int nd = m->ndof;
  for (int s = 0; s < m->lamadr; s++)
    if (!isfinite(y[s])) {
      record_failure(m, d, t, -1, s, "non-finite state");
      return -1;
    }
  if (hz_assemble_forces(m, d, t, y)) return -1;
  memcpy(ydot, y + nd, (size_t)nd * sizeof *ydot);
  for (int j = 0; j < nd; j++) ydot[nd + j] = d->f[j] * m->dof_invmass[j];
  for (int k = 0; k < m->nzstate; k++) ydot[m->zadr + k] = d->zd[k];
  for (int k = 0; k < m->ncon; k++) ydot[m->lamadr + k] = 0.0;
  return 0;
}

/* ADD: the sum of the contributions, or with `absolute` the sum of their magnitudes (the scale
 * against which the Jacobian check judges an entry whose contributions cancel). */
#define ADD(slot, x) (vals[slot] += absolute ? fabs(x) : (x))

static void assemble_jacobian(const hz_model* m, hz_data* d, double t, const double* y,
                              double fsign, int absolute, double* vals) {
  for (int i = 0; i < m->nelem; i++) {
    const hze_type* ty = m->elem_type[i];
    if (!ty->jacobian) continue;
    int adr = m->elem_locadr[i], nl = m->elem_locnum[i], nk = m->elem_connum[i];
    int nz = m->elem_znum[i];
    hze_eval ev;
    hz_gather(m, d, i, t, y, &ev);
    memset(d->jq, 0, (size_t)(nl * nl) * sizeof(double));
    memset(d->jv, 0, (size_t)(nl * nl) * sizeof(double));
    hze_jac jac = {d->jq, d->jv, NULL, NULL, NULL, NULL, NULL, NULL, NULL};
    if (nz) {
      memset(d->jfz, 0, (size_t)(nl * nz) * sizeof(double));
      memset(d->jzq, 0, (size_t)(nl * nz) * sizeof(double));
      memset(d->jzv, 0, (size_t)(nl * nz) * sizeof(double));
      memset(d->jzz, 0, (size_t)(nz * nz) * sizeof(double));
      jac.dfdz = d->jfz;
      jac.dzdq = d->jzq;
      jac.dzdv = d->jzv;
      jac.dzdz = d->jzz;
    }
    if (nk) {
      memset(d->jl, 0, (size_t)(nl * nk) * sizeof(double));
      memset(d->jgq, 0, (size_t)(nl * nk) * sizeof(double));
      memset(d->jgv, 0, (size_t)(nl * nk) * sizeof(double));
      jac.dfdl = d->jl;
      jac.dgdq = d->jgq;
      jac.dgdv = d->jgv;
    }
    ty->jacobian(m->elem_impl[i], &ev, &jac);
    const int* sq = m->slot_q + m->elem_slotadr[i];
    const int* sv = m->slot_v + m->elem_slotadr[i];
    for (int a = 0; a < nl; a++) {
      if (!m->loc_forced[adr + a]) continue;
      double w = fsign * m->dof_invmass[m->loc_dof[adr + a]];
      for (int b = 0; b < nl; b++) {
        ADD(sq[a * nl + b], w * d->jq[a * nl + b]);
        ADD(sv[a * nl + b], w * d->jv[a * nl + b]);
      }
    }
    sq += nl * nl;
    for (int k = 0; k < nk; k++)
      for (int a = 0; a < nl; a++) {
        int slot = sq[k * nl + a];
        if (slot >= 0)
          ADD(slot, fsign * m->dof_invmass[m->loc_dof[adr + a]] * d->jl[a * nk + k]);
      }
    sq += nk * nl;
    sv += nl * nl + nk * nl;
    for (int k = 0; k < nk; k++)
      for (int b = 0; b < nl; b++) {
        ADD(sq[k * nl + b], d->jgq[k * nl + b]);
        ADD(sv[k * nl + b], d->jgv[k * nl + b]);
      }
    if (!nz) continue;
    /* element states: z rows carry no mass; force rows are scaled as above */
    const int* zq = m->zslot + m->elem_zslotadr[i];
    const int *zv = zq + nz * nl, *zz = zv + nz * nl, *fz = zz + nz * nz;
    for (int t2 = 0; t2 < nz * nl; t2++) {
      if (zq[t2] >= 0) ADD(zq[t2], fsign * d->jzq[t2]);
      if (zv[t2] >= 0) ADD(zv[t2], fsign * d->jzv[t2]);
    }
    for (int t2 = 0; t2 < nz * nz; t2++) ADD(zz[t2], fsign * d->jzz[t2]);
    for (int a = 0; a < nl; a++) {
      double w = fsign * m->dof_invmass[m->loc_dof[adr + a]];
      for (int k = 0; k < nz; k++)
        if (fz[a * nz + k] >= 0) ADD(fz[a * nz + k], w * d->jfz[a * nz + k]);
    }
  }
}

#undef ADD

void hz_assemble_jacobian(const hz_model* m, hz_data* d, double t, const double* y, double fsign,
                          double* vals) {
  assemble_jacobian(m, d, t, y, fsign, 0, vals);
}

void hz_jacobian_magnitude(const hz_model* m, hz_data* d, double t, const double* y, double* vals) {
  memset(vals, 0, (size_t)m->nnz * sizeof *vals);
  for (int j = 0; j < m->ndof; j++) vals[m->qv_slot[j]] = 1.0;
  assemble_jacobian(m, d, t, y, 1.0, 1, vals);
}

int hz_jacobian(const hz_model* m, hz_data* d, double t, const double* y, double* vals) {
  memset(vals, 0, (size_t)m->nnz * sizeof *vals);
  for (int j = 0; j < m->ndof; j++) vals[m->qv_slot[j]] = 1.0;
  hz_assemble_jacobian(m, d, t, y, 1.0, vals);
  /* constraint rows have no ODE meaning: their g-blocks stay as assembled (used only by IDA) */
  if (m->ncon) {
    /* zero the g rows so that hz_jacobian is exactly d(hz_rhs)/dy */
    for (int col = 0; col < m->nstate; col++)
      for (int s = m->colptr[col]; s < m->colptr[col + 1]; s++)
        if (m->rowval[s] >= m->lamadr) vals[s] = 0.0;
  }
  return 0;
}

int hz_residual(const hz_model* m, hz_data* d, double t, const double* y, const double* yp,
                double* r) {
  int nd = m->ndof;
  for (int s = 0; s < m->nstate; s++)
    if (!isfinite(y[s])) {
      record_failure(m, d, t, -1, s, "non-finite state");
      return -1;
    }
  if (hz_assemble_forces(m, d, t, y)) return -1;
  for (int j = 0; j < nd; j++) {
    r[j] = yp[j] - y[nd + j];
    r[nd + j] = yp[nd + j] - d->f[j] * m->dof_invmass[j];
  }
  for (int k = 0; k < m->nzstate; k++) r[m->zadr + k] = yp[m->zadr + k] - d->zd[k];
  for (int k = 0; k < m->ncon; k++) r[m->lamadr + k] = d->g[k];
  return 0;
}

int hz_residual_jacobian(const hz_model* m, hz_data* d, double t, const double* y, double cj,
                         double* vals) {
  int nd = m->ndof;
  memset(vals, 0, (size_t)m->nnz * sizeof *vals);
  for (int j = 0; j < nd; j++) {
    vals[m->diag_slot[j]] = cj;
    vals[m->diag_slot[nd + j]] = cj;
    vals[m->qv_slot[j]] = -1.0;
  }
  for (int k = 0; k < m->nzstate; k++) vals[m->diag_slot[m->zadr + k]] = cj;
  hz_assemble_jacobian(m, d, t, y, -1.0, vals);
  return 0;
}

double hz_energy(const hz_model* m, hz_data* d, double t, const double* y) {
  hz_api_check(m && d && d->m == m, "a model and a data made for it (hz_data_new(m))");
  hz_api_check(y != NULL, "a state of m->nstate values");
  double e = 0.0;
  for (int j = 0; j < m->ndof; j++) e += 0.5 * m->dof_mass[j] * y[m->ndof + j] * y[m->ndof + j];
  for (int i = 0; i < m->nelem; i++) {
    if (!m->elem_type[i]->energy) continue;
    hze_eval ev;
    hz_gather(m, d, i, t, y, &ev);
    e += m->elem_type[i]->energy(m->elem_impl[i], &ev);
  }
  return e;
}

int hz_channels(const hz_model* m, hz_data* d, double t, const double* y, double* out) {
  hz_api_check(m && d && d->m == m, "a model and a data made for it (hz_data_new(m))");
  hz_api_check(y && out, "a state of m->nstate values and room for m->nchan channels");
  int nd = m->ndof, need_acc = 0, need_out = 0;
  for (int k = 0; k < m->nchan; k++) {
    need_acc |= m->chan_kind[k] == HZ_CHAN_ACC;
    need_out |= m->chan_kind[k] == HZ_CHAN_ELEMENT;
  }
  if (need_acc && hz_rhs(m, d, t, y, d->ydot)) return -1;
  if (need_out)
    for (int i = 0; i < m->nelem; i++) {
      if (!m->elem_type[i]->outputs || !m->elem_outnum[i]) continue;
      hze_eval ev;
      hz_gather(m, d, i, t, y, &ev);
      m->elem_type[i]->outputs(m->elem_impl[i], &ev, d->eout + m->elem_outadr[i]);
    }
  for (int k = 0; k < m->nchan; k++) {
    int j = m->chan_index[k];
    switch (m->chan_kind[k]) {
      case HZ_CHAN_DISP: out[k] = y[j]; break;
      case HZ_CHAN_VEL: out[k] = y[nd + j]; break;
      case HZ_CHAN_ACC: out[k] = d->ydot[nd + j]; break;
      case HZ_CHAN_ENERGY: out[k] = hz_energy(m, d, t, y); break;
      default: out[k] = d->eout[j]; break;
    }
  }
  return 0;
}

/* Constraints are velocity-level, g(t, q, v) = 0, and their forces are linear in lambda.
 * d/dt g = g_t + g_q v + g_v M^-1 (f0 + F lambda) is affine in lambda: evaluate it at lambda = 0
 * and at unit lambdas and solve the small dense system A lambda = -b. */
static double gdot(const hz_model* m, hz_data* d, double t, const double* y, int k, double* tmp) {
  int n = m->nstate, nx = m->lamadr; /* differential states: q, v, z */
  double h = 1e-7;
  if (hz_rhs(m, d, t, y, d->ydot)) return NAN;
  for (int s = 0; s < nx; s++) tmp[s] = y[s] + h * d->ydot[s];
  for (int s = nx; s < n; s++) tmp[s] = y[s];
  if (hz_assemble_forces(m, d, t + h, tmp)) return NAN;
  double gp = d->g[k];
  for (int s = 0; s < nx; s++) tmp[s] = y[s] - h * d->ydot[s];
  if (hz_assemble_forces(m, d, t - h, tmp)) return NAN;
  double gm = d->g[k];
  return (gp - gm) / (2 * h);
}

int hz_consistent_multipliers(const hz_model* m, hz_data* d, double t, double* y, hz_error* err) {
  int nc = m->ncon, la = m->lamadr;
  if (!nc) return 0;
  double* A = calloc((size_t)(nc * nc), sizeof *A);
  double* b = calloc((size_t)nc, sizeof *b);
  double* tmp = calloc((size_t)m->nstate, sizeof *tmp);
  int rc = 0;
  if (!A || !b || !tmp) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  for (int k = 0; k < nc; k++) y[la + k] = 0.0;
  for (int k = 0; k < nc; k++) b[k] = gdot(m, d, t, y, k, tmp);
  for (int c = 0; c < nc; c++) {
    y[la + c] = 1.0;
    for (int k = 0; k < nc; k++) A[k * nc + c] = gdot(m, d, t, y, k, tmp) - b[k];
    y[la + c] = 0.0;
  }
  /* Gaussian elimination with partial pivoting (nc is small: one row per constraint) */
  for (int c = 0; c < nc; c++) {
    int p = c;
    for (int r = c + 1; r < nc; r++)
      if (fabs(A[r * nc + c]) > fabs(A[p * nc + c])) p = r;
    if (!(fabs(A[p * nc + c]) > 1e-300)) {
      rc = hzu_error(err, HZ_ERR_INPUT,
                     "constraints are redundant or do not act on any mass (multiplier %d)", c);
      goto done;
    }
    for (int k = 0; k < nc; k++) {
      double s = A[c * nc + k];
      A[c * nc + k] = A[p * nc + k];
      A[p * nc + k] = s;
    }
    double s = b[c];
    b[c] = b[p];
    b[p] = s;
    for (int r = c + 1; r < nc; r++) {
      double f = A[r * nc + c] / A[c * nc + c];
      for (int k = c; k < nc; k++) A[r * nc + k] -= f * A[c * nc + k];
      b[r] -= f * b[c];
    }
  }
  for (int c = nc - 1; c >= 0; c--) {
    double s = -b[c];
    for (int k = c + 1; k < nc; k++) s -= A[c * nc + k] * y[la + k];
    y[la + c] = s / A[c * nc + c];
  }
done:
  free(A);
  free(b);
  free(tmp);
  return rc;
}

/* ---- metadata --------------------------------------------------------------------------- */

struct hze_meta {
  hz_meta_fn fn;
  void* user;
  const char* elem;
};

/* api_check: a missing key or text is dropped rather than passed on to the writer */
void hze_meta_real(hze_meta* mt, const char* key, double value, const char* unit) {
  if (mt && key) mt->fn(mt->user, mt->elem, key, NULL, value, unit);
}
void hze_meta_text(hze_meta* mt, const char* key, const char* value) {
  if (mt && key && value) mt->fn(mt->user, mt->elem, key, value, 0.0, NULL);
}

void hz_model_metadata(const hz_model* m, const double* mean_v, hz_meta_fn fn, void* user) {
  hz_api_check(m && fn, "a model and a callback");
  double* lq = calloc((size_t)(m->maxlocal ? m->maxlocal : 1), sizeof *lq);
  double* lv = calloc((size_t)(m->maxlocal ? m->maxlocal : 1), sizeof *lv);
  if (!lq || !lv) goto done;
  for (int i = 0; i < m->nelem; i++) {
    if (!m->elem_type[i]->metadata) continue;
    int adr = m->elem_locadr[i];
    for (int a = 0; a < m->elem_locnum[i]; a++) {
      lq[a] = m->q0[m->loc_dof[adr + a]];
      lv[a] = mean_v ? mean_v[m->loc_dof[adr + a]] : m->v0[m->loc_dof[adr + a]];
    }
    hze_eval ev = {.t = 0.0, .q = lq, .v = lv, .z = m->elem_znum[i] ? m->z0 + m->elem_zadr[i] : NULL};
    hze_meta mt = {fn, user, m->elem_name[i]};
    m->elem_type[i]->metadata(m->elem_impl[i], &ev, &mt);
  }
done:
  free(lq);
  free(lv);
}
