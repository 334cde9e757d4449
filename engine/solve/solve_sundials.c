/*
 * solve_sundials.c — see solve_sundials.h.
 */
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "solve_sundials.h"

int hz_sun_ewt(N_Vector y, N_Vector w, void* user) {
  hz_sun_user* u = user;
  hz_error_weights(u->m, u->d, N_VGetArrayPointer(y), N_VGetArrayPointer(w));
  if (u->o->on_step && u->mem && u->last_step) {
    long nst, netf;
    double t, h;
    int q;
    u->last_step(u->mem, &nst, &t, &h, &q, &netf);
    if (nst > u->nst_seen) { /* it is called again at the same step when a new output begins */
      u->nst_seen = nst;
      u->o->on_step(u->o->on_step_user, t, h, q, netf + u->netf_base);
    }
  }
  return 0;
}

void hz_sun_pattern(const hz_model* m, SUNMatrix J) {
  sunindextype* cp = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rv = SUNSparseMatrix_IndexValues(J);
  for (int c = 0; c <= m->nstate; c++) cp[c] = m->colptr[c];
  for (int s = 0; s < m->nnz; s++) rv[s] = m->rowval[s];
}

int hz_sun_dense(const hz_model* m, const double* vals, SUNMatrix J) {
  if (SUNMatZero(J)) return -1;
  for (int c = 0; c < m->nstate; c++) {
    sunrealtype* col = SUNDenseMatrix_Column(J, c);
    for (int s = m->colptr[c]; s < m->colptr[c + 1]; s++) col[m->rowval[s]] = vals[s];
  }
  return 0;
}

int hz_sun_linsol(const hz_model* m, const hz_options* o, N_Vector y, SUNContext ctx, SUNMatrix* A,
                  SUNLinearSolver* LS) {
  int n = m->nstate;
  if (o->linsol == HZ_KLU || o->linsol == HZ_KLU_FULL) {
    *A = SUNSparseMatrix(n, n, m->nnz, CSC_MAT, ctx);
    *LS = *A ? SUNLinSol_KLU(y, *A, ctx) : NULL;
  } else if (o->linsol == HZ_LAPACK) {
    *A = SUNDenseMatrix(n, n, ctx);
    *LS = *A ? hz_sun_lapack_dense(n, ctx) : NULL;
  } else {
    *A = SUNDenseMatrix(n, n, ctx);
    *LS = *A ? SUNLinSol_Dense(y, *A, ctx) : NULL;
  }
  return *LS == NULL;
}
