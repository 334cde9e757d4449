/*
 * modes.c — linearisation at the operating point and its eigenvalues (physics.md 14.3-14.4).
 *
 * M x'' + C x' + K x = 0 with M = diag(masses), K = -df/dq, C = -df/dv, averaged over the samples
 * of the operating point.  Mass-normalised coordinates z = M^1/2 x make the problem well scaled
 * whatever the mix of translations and rotations.  Undamped with K symmetric: the generalized
 * symmetric problem K x = w^2 M x (LAPACK dsygvd).  Otherwise (damping, the one-sided terms of
 * contacts that read an angle, gyroscopic coupling): the 2n first-order problem
 *     [0 I; -K~ -C~] [z; z'] = lambda [z; z'],   (dgeev)
 * each conjugate pair giving w_n = |lambda|, zeta = -Re(lambda) / |lambda|.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "linear_internal.h"

/* the cancel check of each thread (hz_linear_set_cancel) */
static _Thread_local hz_cancel_fn cancel_fn;
static _Thread_local void* cancel_user;

void hz_linear_set_cancel(hz_cancel_fn fn, void* user) {
  cancel_fn = fn;
  cancel_user = user;
}

int hzl_cancelled(void) { return cancel_fn && cancel_fn(cancel_user); }

double hzl_modes_flops(int n, int symmetric) {
  /* dsygvd: Cholesky n^3/3, reduction to standard form 2n^3, divide and conquer with vectors
   * ~ 4n^3, back-transformation n^3; dgeev on N = 2n with right vectors ~ 25 N^3 */
  double x = (double)n;
  return symmetric ? 10.0 * x * x * x : 25.0 * 8.0 * x * x * x;
}

void hz_modes_options_default(hz_modes_options* o) {
  memset(o, 0, sizeof *o);
  o->point.samples = 1024;
  o->count = 0;
  o->cluster_tol = 1e-6;
  o->rigid_hz = 1e-3;
}

void hz_linearization_free(hz_linearization* lin) {
  if (!lin) return;
  free(lin->dof);
  free(lin->M);
  free(lin->K);
  free(lin->C);
  free(lin->kadr);
  free(lin->knum);
  free(lin->kdofadr);
  free(lin->kdof);
  free(lin->Ke);
  memset(lin, 0, sizeof *lin);
}

int hz_linearize(const hz_model* m, hz_data* d, const double* y, const hz_point_options* o,
                 hz_linearization* lin, hz_error* err) {
  memset(lin, 0, sizeof *lin);
  if (hzl_no_states(m, err)) return HZ_ERR_INPUT;
  int nd = m->ndof, rc = 0;
  if (nd > HZL_MAX_DOF)
    return hzu_error(err, HZ_ERR_INPUT,
                     "linearisation: %d DOFs, the dense analysis handles at most %d", nd,
                     HZL_MAX_DOF);
  double* ys = NULL;
  double *Kq = NULL, *Cv = NULL, *ke = NULL, *yk = NULL;
  int *keadr = NULL, *held = NULL, *map = NULL;
  if (!y) {
    hz_static_options so;
    hz_static_options_default(&so);
    so.point = *o;
    ys = calloc((size_t)m->nstate, sizeof *ys);
    if (!ys) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    if ((rc = hz_static_solve(m, d, &so, ys, NULL, err))) goto done;
    y = ys;
  }
  keadr = calloc((size_t)m->nelem + 1, sizeof *keadr);
  held = calloc((size_t)nd, sizeof *held);
  map = calloc((size_t)nd, sizeof *map);
  if (!keadr || !held || !map) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  for (int e = 0; e < m->nelem; e++)
    keadr[e + 1] = keadr[e] + m->elem_locnum[e] * m->elem_locnum[e];
  Kq = calloc((size_t)nd * nd, sizeof *Kq);
  Cv = calloc((size_t)nd * nd, sizeof *Cv);
  ke = calloc((size_t)(keadr[m->nelem] ? keadr[m->nelem] : 1), sizeof *ke);
  yk = calloc((size_t)m->nstate, sizeof *yk);
  if (!Kq || !Cv || !ke || !yk) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  int nheld = hzl_held_dofs(m, d, y, held, err);
  if (nheld < 0) {
    rc = err->code;
    goto done;
  }
  hzl_points p;
  hzl_points_setup(m, o, &p);
  if (o->frozen && !o->angle) p.tau0 = 0; /* exactly at y */
  for (int k = 0; k < p.n; k++) {
    if (hzl_cancelled()) {
      rc = hzu_error(err, HZ_ERR_CANCELLED, "linearisation: cancelled (sample %d of %d)", k, p.n);
      goto done;
    }
    if (o->frozen) {
      memcpy(yk, y, (size_t)m->nstate * sizeof *yk);
      if (p.tau0 != 0) hzl_point_state(m, &p, k, y, yk);
    } else {
      hzl_point_state(m, &p, k, y, yk);
    }
    hzl_accumulate(m, d, p.t + p.tau0 + k * p.dtau, yk, 1.0 / p.n, Kq, Cv, ke, keadr);
  }
  int n = 0;
  for (int j = 0; j < nd; j++) map[j] = held[j] ? -1 : n++;
  lin->n = n;
  lin->nelem = m->nelem;
  lin->dof = malloc((size_t)(n ? n : 1) * sizeof *lin->dof);
  lin->M = malloc((size_t)(n ? n : 1) * sizeof *lin->M);
  lin->K = malloc((size_t)(n ? n : 1) * (n ? n : 1) * sizeof *lin->K);
  lin->C = malloc((size_t)(n ? n : 1) * (n ? n : 1) * sizeof *lin->C);
  lin->kadr = calloc((size_t)m->nelem + 1, sizeof *lin->kadr);
  lin->knum = calloc((size_t)m->nelem + 1, sizeof *lin->knum);
  lin->kdofadr = calloc((size_t)m->nelem + 1, sizeof *lin->kdofadr);
  lin->kdof = calloc((size_t)(m->nlocal ? m->nlocal : 1), sizeof *lin->kdof);
  lin->Ke = calloc((size_t)(keadr[m->nelem] ? keadr[m->nelem] : 1), sizeof *lin->Ke);
  if (!lin->dof || !lin->M || !lin->K || !lin->C || !lin->kadr || !lin->knum || !lin->kdofadr ||
      !lin->kdof || !lin->Ke) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  for (int j = 0; j < nd; j++)
    if (map[j] >= 0) {
      int i = map[j];
      lin->dof[i] = j;
      lin->M[i] = m->dof_mass[j];
      for (int l = 0; l < nd; l++)
        if (map[l] >= 0) {
          lin->K[(size_t)i * n + map[l]] = -Kq[(size_t)j * nd + l];
          lin->C[(size_t)i * n + map[l]] = -Cv[(size_t)j * nd + l];
        }
    }
  int ka = 0, kd = 0;
  for (int e = 0; e < m->nelem; e++) {
    int adr = m->elem_locadr[e], nl = m->elem_locnum[e], c = 0;
    int loc[64];
    lin->kadr[e] = ka;
    lin->kdofadr[e] = kd;
    for (int a = 0; a < nl; a++)
      if (map[m->loc_dof[adr + a]] >= 0) lin->kdof[kd + c++] = map[m->loc_dof[adr + a]];
    lin->knum[e] = c;
    /* the element's block over its kept DOFs, symmetrised: 1/2 x^T Ke x is its strain energy */
    int ci = 0;
    for (int a = 0; a < nl && ci < 64; a++)
      if (map[m->loc_dof[adr + a]] >= 0) loc[ci++] = a;
    if (ci < c) c = lin->knum[e] = ci; /* more than 64 kept DOFs on one element: truncated */
    for (int r = 0; r < c; r++)
      for (int s = 0; s < c; s++) {
        const double* b = ke + keadr[e];
        lin->Ke[ka + r * c + s] = -0.5 * (b[loc[r] * nl + loc[s]] + b[loc[s] * nl + loc[r]]);
      }
    ka += c * c;
    kd += c;
  }
done:
  free(ys);
  free(Kq);
  free(Cv);
  free(ke);
  free(yk);
  free(keadr);
  free(held);
  free(map);
  if (rc) hz_linearization_free(lin);
  return rc;
}

void hz_modes_free(hz_modes_result* r) {
  if (!r) return;
  free(r->freq_hz);
  free(r->damped_hz);
  free(r->damping);
  free(r->multiplicity);
  free(r->set);
  free(r->shape);
  free(r->strain);
  free(r->kinetic);
  memset(r, 0, sizeof *r);
}

typedef struct root {
  double wn, wd, zeta;
  int col; /* eigenvector column; state-space: real part at col, imaginary at col + 1 */
} root;

static int by_frequency(const void* a, const void* b) {
  const root *x = a, *y = b;
  if (x->wn != y->wn) return x->wn < y->wn ? -1 : 1;
  return x->col - y->col;
}

int hz_modes_of(const hz_model* m, const hz_linearization* lin, const hz_modes_options* o,
                hz_modes_result* r, hz_error* err) {
  memset(r, 0, sizeof *r);
  int n = lin->n, rc = 0;
  r->ndof = m->ndof;
  r->nelem = m->nelem;
  r->nheld = m->ndof - n;
  if (n == 0) return 0;
  double kscale = 0, cscale = 0, asym = 0;
  double* sq = malloc((size_t)n * sizeof *sq); /* M^-1/2 */
  root* roots = calloc((size_t)2 * n, sizeof *roots);
  double *A = NULL, *B = NULL, *w = NULL, *wr = NULL, *wi = NULL, *vr = NULL;
  double complex* phi = malloc((size_t)n * sizeof *phi);
  if (!sq || !roots || !phi) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  for (int i = 0; i < n; i++) sq[i] = 1.0 / sqrt(lin->M[i]);
  for (size_t k = 0; k < (size_t)n * n; k++) {
    size_t i = k / n, j = k % n;
    double kt = lin->K[k] * sq[i] * sq[j];
    kscale = fmax(kscale, fabs(kt));
    cscale = fmax(cscale, fabs(lin->C[k] * sq[i] * sq[j]));
    asym = fmax(asym, fabs(kt - lin->K[j * n + i] * sq[i] * sq[j]));
  }
  int symmetric = cscale == 0 && asym <= 1e-12 * kscale;
  r->method = symmetric ? HZ_MODES_SYMMETRIC : HZ_MODES_STATE_SPACE;
  /* the dense eigen-solve is one LAPACK call: bound its work before it starts */
  double gflop = hzl_modes_flops(n, symmetric) / 1e9;
  double budget = (double)hzu_limit(HZU_LIM_LINEAR_GFLOP);
  if (gflop > budget) {
    rc = hzu_error(err, HZ_ERR_INPUT,
                   "modes: the %s eigenproblem of %d DOFs costs about %.3g GFLOP, above the "
                   "limit of %.0f GFLOP (raise it with %s)",
                   symmetric ? "symmetric" : "damped state-space", n, gflop, budget,
                   hzu_limit_env(HZU_LIM_LINEAR_GFLOP));
    goto done;
  }
  if (hzl_cancelled()) {
    rc = hzu_error(err, HZ_ERR_CANCELLED, "modes: cancelled");
    goto done;
  }
  double wrigid = 2 * M_PI * o->rigid_hz;
  int nroot = 0, ncol;
  if (symmetric) {
    ncol = n;
    A = malloc((size_t)n * n * sizeof *A);
    B = calloc((size_t)n * n, sizeof *B);
    w = malloc((size_t)n * sizeof *w);
    if (!A || !B || !w) {
      rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
      goto done;
    }
    for (size_t k = 0; k < (size_t)n * n; k++) {
      size_t i = k / n, j = k % n;
      A[k] = 0.5 * (lin->K[k] + lin->K[j * n + i]) * sq[i] * sq[j];
    }
    for (int i = 0; i < n; i++) B[(size_t)i * n + i] = 1.0;
    int info = LAPACKE_dsygvd(LAPACK_ROW_MAJOR, 1, 'V', 'U', n, A, n, B, n, w);
    if (info) {
      rc = hzu_error(err, HZ_ERR_SOLVER, "modes: LAPACK dsygvd failed (info %d)", info);
      goto done;
    }
    for (int k = 0; k < n; k++) {
      double wn = w[k] > 0 ? sqrt(w[k]) : 0.0;
      if (wn < wrigid || w[k] <= 0) {
        if (fabs(w[k]) < wrigid * wrigid || w[k] > 0)
          r->nrigid++;
        else
          r->noverdamped++; /* negative stiffness: a divergent root */
        continue;
      }
      roots[nroot++] = (root){wn, wn, 0.0, k};
    }
  } else {
    int n2 = 2 * n;
    ncol = n2;
    A = calloc((size_t)n2 * n2, sizeof *A);
    wr = malloc((size_t)n2 * sizeof *wr);
    wi = malloc((size_t)n2 * sizeof *wi);
    vr = malloc((size_t)n2 * n2 * sizeof *vr);
    if (!A || !wr || !wi || !vr) {
      rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory (the state-space problem is %d x %d)", n2,
                     n2);
      goto done;
    }
    for (int i = 0; i < n; i++) {
      A[(size_t)i * n2 + n + i] = 1.0;
      for (int j = 0; j < n; j++) {
        A[(size_t)(n + i) * n2 + j] = -lin->K[(size_t)i * n + j] * sq[i] * sq[j];
        A[(size_t)(n + i) * n2 + n + j] = -lin->C[(size_t)i * n + j] * sq[i] * sq[j];
      }
    }
    int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n2, A, n2, wr, wi, NULL, 1, vr, n2);
    if (info) {
      rc = hzu_error(err, HZ_ERR_SOLVER, "modes: LAPACK dgeev failed (info %d)", info);
      goto done;
    }
    for (int k = 0; k < n2; k++) {
      double wn = hypot(wr[k], wi[k]);
      if (wn < wrigid) {
        r->nrigid++;
        continue;
      }
      if (wi[k] == 0.0) {
        r->noverdamped++;
        continue;
      }
      if (wi[k] < 0) continue; /* the conjugate of the root before */
      roots[nroot++] = (root){wn, wi[k], -wr[k] / wn, k};
    }
    /* a conjugate pair counts once among the rigid roots */
  }
  qsort(roots, (size_t)nroot, sizeof *roots, by_frequency);
  int keep = (o->count > 0 && o->count < nroot) ? o->count : nroot;
  /* degenerate sets over all roots, so a set cut by --count keeps its true multiplicity */
  int* setof = malloc((size_t)(nroot ? nroot : 1) * sizeof *setof);
  if (!setof) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  for (int k = 0; k < nroot; k++)
    setof[k] =
        (k > 0 && roots[k].wn - roots[k - 1].wn <= o->cluster_tol * roots[k].wn) ? setof[k - 1] : k;
  int nd = m->ndof, ne = m->nelem;
  r->nmode = keep;
  r->freq_hz = calloc((size_t)(keep ? keep : 1), sizeof *r->freq_hz);
  r->damped_hz = calloc((size_t)(keep ? keep : 1), sizeof *r->damped_hz);
  r->damping = calloc((size_t)(keep ? keep : 1), sizeof *r->damping);
  r->multiplicity = calloc((size_t)(keep ? keep : 1), sizeof *r->multiplicity);
  r->set = calloc((size_t)(keep ? keep : 1), sizeof *r->set);
  r->shape = calloc((size_t)(keep ? keep : 1) * nd, sizeof *r->shape);
  r->strain = calloc((size_t)(keep ? keep : 1) * (ne ? ne : 1), sizeof *r->strain);
  r->kinetic = calloc((size_t)(keep ? keep : 1) * (ne ? ne : 1), sizeof *r->kinetic);
  if (!r->freq_hz || !r->damped_hz || !r->damping || !r->multiplicity || !r->set || !r->shape ||
      !r->strain || !r->kinetic) {
    free(setof);
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  for (int k = 0; k < keep; k++) {
    const root* rt = &roots[k];
    r->freq_hz[k] = rt->wn / (2 * M_PI);
    r->damped_hz[k] = rt->wd / (2 * M_PI);
    r->damping[k] = rt->zeta;
    r->set[k] = setof[k];
    int mult = 0;
    for (int l = 0; l < nroot; l++) mult += setof[l] == setof[k];
    r->multiplicity[k] = mult;
    /* the displacement part of the eigenvector, back in x = M^-1/2 z */
    for (int i = 0; i < n; i++) {
      if (symmetric)
        phi[i] = A[(size_t)i * ncol + rt->col] * sq[i];
      else
        phi[i] = (vr[(size_t)i * ncol + rt->col] + I * vr[(size_t)i * ncol + rt->col + 1]) * sq[i];
    }
    int big = 0;
    for (int i = 1; i < n; i++)
      if (cabs(phi[i]) > cabs(phi[big]) * (1 + 1e-12)) big = i;
    double complex rot =
        cabs(phi[big]) > 0 ? conj(phi[big]) / (cabs(phi[big]) * cabs(phi[big])) : 1;
    for (int i = 0; i < n; i++) phi[i] *= rot;
    for (int i = 0; i < n; i++) r->shape[(size_t)k * nd + lin->dof[i]] = creal(phi[i]);
    /* energy shares: 1/2 phi^H Ke phi per element, 1/2 m |phi|^2 per body */
    double es = 0, ek = 0;
    for (int e = 0; e < ne; e++) {
      int c = lin->knum[e];
      const int* kd = lin->kdof + lin->kdofadr[e];
      const double* b = lin->Ke + lin->kadr[e];
      double complex s = 0;
      for (int a = 0; a < c; a++)
        for (int bb = 0; bb < c; bb++) s += conj(phi[kd[a]]) * b[a * c + bb] * phi[kd[bb]];
      r->strain[(size_t)k * ne + e] = 0.5 * creal(s);
      es += 0.5 * creal(s);
    }
    for (int i = 0; i < n; i++) {
      double t = 0.5 * lin->M[i] * creal(phi[i] * conj(phi[i]));
      int body = m->dof_elem[lin->dof[i]];
      if (body >= 0 && body < ne) r->kinetic[(size_t)k * ne + body] += t;
      ek += t;
    }
    for (int e = 0; e < ne; e++) {
      r->strain[(size_t)k * ne + e] = es != 0 ? r->strain[(size_t)k * ne + e] / es : 0.0;
      r->kinetic[(size_t)k * ne + e] = ek != 0 ? r->kinetic[(size_t)k * ne + e] / ek : 0.0;
    }
  }
  free(setof);
done:
  free(sq);
  free(roots);
  free(phi);
  free(A);
  free(B);
  free(w);
  free(wr);
  free(wi);
  free(vr);
  if (rc) hz_modes_free(r);
  return rc;
}

int hz_modes(const hz_model* m, hz_data* d, const double* y, const hz_modes_options* o,
             hz_modes_result* r, hz_error* err) {
  memset(r, 0, sizeof *r);
  hz_linearization lin;
  int rc = hz_linearize(m, d, y, &o->point, &lin, err);
  if (rc) return rc;
  rc = hz_modes_of(m, &lin, o, r, err);
  hz_linearization_free(&lin);
  return rc;
}
