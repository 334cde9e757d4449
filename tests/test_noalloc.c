/*
 * test_noalloc.c — nothing allocates in the right-hand side or the Jacobian assembly.  The
 * test binary is linked with --wrap=malloc/calloc/realloc/free, so every allocation the engine
 * and the elements make passes through the counters below; 10,000 evaluations of the reference
 * gearbox (bearings with defects, a spalled mesh) must make none.
 */
#include <stddef.h>

#include "internal.h"
#include "test_util.h"

void* __real_malloc(size_t n);
void* __real_calloc(size_t n, size_t s);
void* __real_realloc(void* p, size_t n);
static long allocations;
void* __wrap_malloc(size_t n) {
  allocations++;
  return __real_malloc(n);
}
void* __wrap_calloc(size_t n, size_t s) {
  allocations++;
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, size_t n) {
  allocations++;
  return __real_realloc(p, n);
}

int main(void) {
  hz_override sets[3] = {{"defect", "inner"}, {"spall", "true"}, {"spall_width_mm", "10"}};
  hz_model* m = hzt_model("models/gearbox_24dof.lua", sets, 3);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  double* y = calloc((size_t)m->nstate, sizeof *y);
  double* yp = calloc((size_t)m->nstate, sizeof *yp);
  double* f = calloc((size_t)m->nstate, sizeof *f);
  double* vals = calloc((size_t)m->nnz, sizeof *vals);
  double* out = calloc((size_t)m->nchan, sizeof *out);
  hz_initial_state(m, y);
  long before = allocations;
  for (int i = 0; i < 10000; i++) {
    double t = 1e-5 * i;
    y[m->ndof + 2] += 1e-3; /* move the state a little: balls and teeth go in and out of contact */
    y[2] += 157.08 * 1e-5;
    hz_rhs(m, d, t, y, f);
    if (i % 10 == 0) hz_jacobian(m, d, t, y, vals);
    if (i % 10 == 5) hz_residual(m, d, t, y, yp, f), hz_residual_jacobian(m, d, t, y, 1e4, vals);
    if (i % 100 == 0) hz_channels(m, d, t, y, out);
  }
  long during = allocations - before;
  CHECK(during == 0, "%ld allocations in 10,000 right-hand sides, 1,000 Jacobians and 100 samples", during);
  printf("  --  gearbox: %ld allocations in 10,000 RHS, 2,000 Jacobian and 100 channel evaluations\n", during);
  /* the counter works: compiling a model allocates */
  before = allocations;
  hz_model* m2 = hzt_model("models/examples/two_mass.lua", NULL, 0);
  CHECK(allocations - before > 10, "the allocation counter saw %ld allocations while compiling", allocations - before);
  hz_model_free(m2);
  free(y), free(yp), free(f), free(vals), free(out);
  hz_data_free(d);
  hz_model_free(m);
  return hzt_finish();
}
