/*
 * linear_coupling.h — the linear spring-damper law shared by `spring` (translations) and
 * `shaft` (rotations): F = k (q_a - q_b) + c (v_a - v_b), acting -F on a and +F on b.
 * Either side may be ground.  Not an element type itself.
 */
#ifndef HZ_LINEAR_COUPLING_H
#define HZ_LINEAR_COUPLING_H

#include "hertz_element.h"

typedef struct hzc_linear_coupling {
  int a, b;     /* local DOF index, or HZE_GROUND */
  double k, c;  /* stiffness, damping */
} hzc_linear_coupling;

/* Parameter indices every user of this law must put first in its table. */
enum { HZC_LC_A, HZC_LC_B, HZC_LC_K, HZC_LC_C, HZC_LC_NPARAM };

/* Binds a and b, checks they are of `kind`, copies k and c; on success *impl is malloc'ed. */
int hzc_linear_coupling_declare(hze_build* b, void** impl, hze_dof_kind kind, const char* force_name,
                               const char* force_unit, const char* defl_unit);
void hzc_linear_coupling_forces(const void* impl, const hze_eval* ev, double* f, double* g);
void hzc_linear_coupling_jacobian(const void* impl, const hze_eval* ev, hze_jac* jac);
void hzc_linear_coupling_outputs(const void* impl, const hze_eval* ev, double* out);
double hzc_linear_coupling_energy(const void* impl, const hze_eval* ev);
void hzc_linear_coupling_destroy(void* impl);

#endif
