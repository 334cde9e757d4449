/*
 * frf.c — frequency responses of the linearisation (physics.md 14.5): for each frequency the
 * complex dynamic stiffness K - w^2 M + i w C is factored and solved for a unit force on the
 * input DOF; the output is the accelerance -w^2 x_out.
 *
 * The dynamic stiffness has the sparsity of the model's Jacobian (each element couples a few
 * DOFs), so it is factored sparse (KLU, complex): one symbolic analysis for all frequencies, one
 * numeric factorisation per frequency.  The work of the first factorisation, times the number
 * of frequencies, is the cost of the whole response; above the linear-analysis budget
 * (HERTZ_MAX_LINEAR_GFLOP) it is refused before the rest is done.  The cancel check of the
 * calling thread is polled between frequencies.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <klu.h>

#include "linear_internal.h"

int hz_frf(const hz_model* m, const hz_linearization* lin, int in, int out, const double* f_hz,
           int nf, double* re, double* im, hz_error* err) {
  if (in < 0 || in >= m->ndof || out < 0 || out >= m->ndof)
    return hzu_error(err, HZ_ERR_INPUT, "frf: DOF index out of range");
  if (nf < 0) return hzu_error(err, HZ_ERR_INPUT, "frf: %d frequencies", nf);
  int n = lin->n, li = -1, lo = -1;
  for (int i = 0; i < n; i++) {
    if (lin->dof[i] == in) li = i;
    if (lin->dof[i] == out) lo = i;
  }
  if (li < 0 || lo < 0)
    return hzu_error(err, HZ_ERR_INPUT, "frf: DOF '%s' is held by a constraint",
                     m->dof_name[li < 0 ? in : out]);
  /* the pattern: every entry of K or C, and the diagonal (M), column by column */
  long nnz = 0;
  for (size_t k = 0; k < (size_t)n * n; k++)
    nnz += lin->K[k] != 0 || lin->C[k] != 0 || k / n == k % n;
  if (nnz > INT32_MAX / 2) return hzu_error(err, HZ_ERR_INPUT, "frf: %ld nonzeros", nnz);
  int* Ap = malloc(((size_t)n + 1) * sizeof *Ap);
  int* Ai = malloc((size_t)(nnz ? nnz : 1) * sizeof *Ai);
  double* Ax = malloc((size_t)(nnz ? nnz : 1) * 2 * sizeof *Ax); /* re, im interleaved */
  double* b = malloc(((size_t)n ? (size_t)n : 1) * 2 * sizeof *b);
  klu_common common;
  klu_symbolic* sym = NULL;
  klu_numeric* num = NULL;
  int rc = 0;
  if (!Ap || !Ai || !Ax || !b) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  Ap[0] = 0;
  for (int j = 0, c = 0; j < n; j++) {
    for (int i = 0; i < n; i++) {
      size_t k = (size_t)i * n + j;
      if (lin->K[k] != 0 || lin->C[k] != 0 || i == j) Ai[c++] = i;
    }
    Ap[j + 1] = c;
  }
  klu_defaults(&common);
  common.tol = 1.0; /* partial pivoting by magnitude, as a dense LU: accuracy over speed */
  sym = n ? klu_analyze(n, Ap, Ai, &common) : NULL;
  if (n && !sym) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "frf: the sparse analysis of %d DOFs failed (KLU %d)", n,
                   common.status);
    goto done;
  }
  double budget = (double)hzu_limit(HZU_LIM_LINEAR_GFLOP);
  for (int k = 0; k < nf && n; k++) {
    if (hzl_cancelled()) {
      rc = hzu_error(err, HZ_ERR_CANCELLED, "frf: cancelled at %.6g Hz (%d of %d frequencies)",
                     f_hz[k], k, nf);
      goto done;
    }
    double w = 2 * M_PI * f_hz[k];
    for (int j = 0; j < n; j++)
      for (int p = Ap[j]; p < Ap[j + 1]; p++) {
        size_t e = (size_t)Ai[p] * n + j;
        Ax[2 * p] = lin->K[e] - (Ai[p] == j ? w * w * lin->M[j] : 0.0);
        Ax[2 * p + 1] = w * lin->C[e];
      }
    if (num) klu_z_free_numeric(&num, &common);
    num = klu_z_factor(Ap, Ai, Ax, sym, &common);
    if (!num) {
      if (common.status == KLU_SINGULAR)
        rc = hzu_error(err, HZ_ERR_SOLVER,
                       "frf: the dynamic stiffness is singular at %.6g Hz (an undamped mode or a "
                       "free rigid-body motion)",
                       f_hz[k]);
      else
        rc = hzu_error(err, HZ_ERR_MEMORY, "frf: factoring %d DOFs at %.6g Hz failed (KLU %d)", n,
                       f_hz[k], common.status);
      goto done;
    }
    if (k == 0 && klu_z_flops(sym, num, &common)) {
      /* factor + solve of one frequency (complex: 4 real flops per multiply-add), times nf.
       * Sparse code runs at about a twentieth of the rate of dense LAPACK (measured: a 3000-DOF
       * chain, 1.8e5 flops a frequency in 0.6 ms, 0.3 GFLOP/s, against 5-20 GFLOP/s for the
       * eigen-solve on the same machine), so its flops count 20 times against the budget, which
       * is meant as time. */
      double per = 20.0 * 4.0 * (common.flops + 2.0 * ((double)num->lnz + (double)num->unz));
      double total = per * nf / 1e9;
      if (total > budget) {
        rc = hzu_error(err, HZ_ERR_INPUT,
                       "frf: %d frequencies of the %d-DOF dynamic stiffness cost about %.3g GFLOP "
                       "(%.3g per frequency), above the limit of %.0f GFLOP (raise it with %s, or "
                       "ask for fewer points)",
                       nf, n, total, per / 1e9, budget, hzu_limit_env(HZU_LIM_LINEAR_GFLOP));
        goto done;
      }
    }
    memset(b, 0, (size_t)n * 2 * sizeof *b);
    b[2 * li] = 1.0;
    if (!klu_z_solve(sym, num, n, 1, b, &common)) {
      rc = hzu_error(err, HZ_ERR_SOLVER, "frf: solving at %.6g Hz failed (KLU %d)", f_hz[k],
                     common.status);
      goto done;
    }
    re[k] = -w * w * b[2 * lo];
    im[k] = -w * w * b[2 * lo + 1];
  }
done:
  if (num) klu_z_free_numeric(&num, &common);
  if (sym) klu_free_symbolic(&sym, &common);
  free(Ap);
  free(Ai);
  free(Ax);
  free(b);
  return rc;
}
