/*
 * integrators.c — the integrator table and the names users type for integrators and linear
 * solvers.  A new integrator is one file in engine/solve/ that defines an hz_integrator (its
 * name, flags and `open`) plus its line in `table` below (and the extern beside it); the output
 * loop, the option checks, the CLI, the sweep parser and the sidecar all read this table.
 */
#include <pthread.h>
#include <string.h>

#include "internal.h"

extern const hz_integrator hz_integrator_cvode; /* solve_cvode.c */
extern const hz_integrator hz_integrator_ida;   /* solve_ida.c */
extern const hz_integrator hz_integrator_erk;   /* solve_erk.c */

static const hz_integrator* const table[] = {
    &hz_integrator_cvode, /* HZ_CVODE */
    &hz_integrator_ida,   /* HZ_IDA */
    &hz_integrator_erk,   /* HZ_ERK */
};
#define NTABLE ((int)(sizeof table / sizeof *table))

static const char* const linsol_names[HZ_NLINSOL] = {"klu", "dense", "klu-full", "lapack"};

int hz_solver_count(void) { return NTABLE; }

const hz_integrator* hz_integrator_of(hz_solver s) {
  return ((int)s >= 0 && (int)s < NTABLE) ? table[s] : NULL;
}

const char* hz_solver_name(hz_solver s) {
  const hz_integrator* in = hz_integrator_of(s);
  return in ? in->name : NULL;
}

const char* hz_solver_label(hz_solver s) {
  const hz_integrator* in = hz_integrator_of(s);
  return in ? in->label : NULL;
}

int hz_solver_with(unsigned flags, hz_solver* out) {
  for (int i = 0; i < NTABLE; i++)
    if ((table[i]->flags & flags) == flags) return *out = (hz_solver)i, 0;
  return -1;
}

unsigned hz_solver_flags(hz_solver s) {
  const hz_integrator* in = hz_integrator_of(s);
  return in ? in->flags : 0u;
}

int hz_solver_from_name(const char* name, hz_solver* out) {
  for (int i = 0; name && i < NTABLE; i++)
    if (strcmp(name, table[i]->name) == 0) return *out = (hz_solver)i, 0;
  return -1;
}

const char* hz_linsol_name(hz_linsol s) {
  return ((int)s >= 0 && s < HZ_NLINSOL) ? linsol_names[s] : NULL;
}

int hz_linsol_from_name(const char* name, hz_linsol* out) {
  for (int i = 0; name && i < HZ_NLINSOL; i++)
    if (strcmp(name, linsol_names[i]) == 0) return *out = (hz_linsol)i, 0;
  return -1;
}

/* "a, b or c" from a list of names, built once */
static char solver_list[256], linsol_list[128];
static pthread_once_t lists_once = PTHREAD_ONCE_INIT;

static void join(char* buf, size_t n, const char* const* names, int count) {
  buf[0] = '\0';
  for (int i = 0; i < count; i++) {
    if (i) strncat(buf, i + 1 == count ? " or " : ", ", n - strlen(buf) - 1);
    strncat(buf, names[i], n - strlen(buf) - 1);
  }
}

static void build_lists(void) {
  const char* names[NTABLE];
  for (int i = 0; i < NTABLE; i++) names[i] = table[i]->name;
  join(solver_list, sizeof solver_list, names, NTABLE);
  join(linsol_list, sizeof linsol_list, linsol_names, HZ_NLINSOL);
}

const char* hz_solver_names(void) {
  pthread_once(&lists_once, build_lists);
  return solver_list;
}

const char* hz_linsol_names(void) {
  pthread_once(&lists_once, build_lists);
  return linsol_list;
}
