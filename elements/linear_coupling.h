/*
 * linear_coupling.h — the linear spring-damper law shared by `spring` (translations) and
 * `shaft` (rotations): F = k (q_a - q_b) + c (v_a - v_b), acting -F on a and +F on b.
 * Either side may be ground.  Not an element type itself.
 */
#ifndef HZ_LINEAR_COUPLING_H
#define HZ_LINEAR_COUPLING_H

#include "hertz_element.h"

typedef struct hz_linear_coupling {
  int a, b;     /* local DOF index, or HZE_GROUND */
  double k, c;  /* stiffness, damping */
} hz_linear_coupling;

/* Parameter indices every user of this law must put first in its table. */
enum { HZ_LC_A, HZ_LC_B, HZ_LC_K, HZ_LC_C, HZ_LC_NPARAM };

/* Binds a and b, checks they are of `kind`, copies k and c; on success *impl is malloc'ed. */
int hz_linear_coupling_declare(hze_build* b, void** impl, hze_dof_kind kind, const char* force_name,
                               const char* force_unit, const char* defl_unit);
void hz_linear_coupling_forces(const void* impl, const hze_eval* ev, double* f, double* g);
void hz_linear_coupling_jacobian(const void* impl, const hze_eval* ev, hze_jac* jac);
void hz_linear_coupling_outputs(const void* impl, const hze_eval* ev, double* out);
double hz_linear_coupling_energy(const void* impl, const hze_eval* ev);
void hz_linear_coupling_destroy(void* impl);

#endif
