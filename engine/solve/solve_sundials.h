/*
 * solve_sundials.h — what the SUNDIALS drivers (CVODE, IDA, ARKODE) share: the user data every
 * callback receives, the error-weight callback, and moving the cached CSC pattern into SUNDIALS
 * matrices.
 */
#ifndef HZ_SOLVE_SUNDIALS_H
#define HZ_SOLVE_SUNDIALS_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "internal.h"

typedef struct hz_sun_user {
  const hz_model* m;
  hz_data* d;
  const hz_options* o;
  double* vals; /* (nnz) scratch for the dense path */
  /* the step hook (o->on_step): the integrator's memory and how to ask it about its last step */
  void* mem;
  void (*last_step)(void* mem, long* nst, double* t, double* h, int* order, long* netf);
  long nst_seen;   /* steps already reported */
  long netf_base;  /* error-test failures before the latest re-initialisation (it zeroes them) */
  long jac_evals;  /* counted by the CVODE linear-system function (CVODE does not) */
  int pattern_set; /* the sparse Newton matrix has its index arrays */
  double gamma;    /* of the latest Newton matrix (the reduced KLU solver factors with it) */
} hz_sun_user;

/* The error weights of hz_error_weights, as a CVEwtFn / IDAEwtFn / ARKEwtFn.  SUNDIALS calls it
 * before every step but the first, so it also reports each newly accepted step to o->on_step. */
int hz_sun_ewt(N_Vector y, N_Vector w, void* user);
/* Faster kernels for the vector operations that dominate a step on a small state
 * (engine/solve/nvector_small.c); call on the template vector before the integrator clones it. */
void hz_sun_small_vector_ops(N_Vector v);
/* CVODE's Newton systems solved with KLU once the q rows are eliminated
 * (engine/solve/linsol_reduced.c): J from u->vals, gamma from u->gamma; NULL with constraints or
 * out of memory. */
SUNLinearSolver hz_sun_reduced_klu(const hz_model* m, const hz_sun_user* u, SUNContext ctx);
/* LAPACK's dense LU (dgetrf/dgetrs) on an n x n SUNDenseMatrix (engine/solve/linsol_lapack.c). */
SUNLinearSolver hz_sun_lapack_dense(int n, SUNContext ctx);
/* A sparse Jacobian's index arrays from the cached pattern (SUNDIALS zeroes them each time). */
void hz_sun_pattern(const hz_model* m, SUNMatrix J);
/* The pattern's values scattered into a dense matrix; 0, or -1 if it could not be zeroed. */
int hz_sun_dense(const hz_model* m, const double* vals, SUNMatrix J);
/* KLU on the cached pattern, or dense LU; 0 or non-zero. */
int hz_sun_linsol(const hz_model* m, const hz_options* o, N_Vector y, SUNContext ctx, SUNMatrix* A,
                  SUNLinearSolver* LS);

#endif
