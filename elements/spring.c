/*
 * spring.c — linear translational spring-damper between two DOFs, or a DOF and ground.
 * F = k (q_a - q_b) + c (v_a - v_b); -F on a, +F on b.  physics.md 1 (Ks/Cs, Kh/Ch).
 */
#include <math.h>

#include "linear_coupling.h"

static const hze_param params[HZC_LC_NPARAM] = {
    [HZC_LC_A] = {"a", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "first DOF (a translation)", NULL, 0},
    [HZC_LC_B] = {"b", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                 "second DOF, or \"ground\" (default)", NULL, 0},
    [HZC_LC_K] = {"k", HZE_REAL, "N/m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
                 "stiffness", NULL, 0},
    [HZC_LC_C] = {"c", HZE_REAL, "N*s/m", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "viscous damping (negative: self-excitation, with a warning)", NULL, 0},
};

static int declare(hze_build* b, void** impl) {
  return hzc_linear_coupling_declare(b, impl, HZE_DISPLACEMENT, "force", "N", "m");
}

const hze_type hze_spring_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "spring",
    .doc = "Linear spring-damper between two translational DOFs or a DOF and ground.",
    .params = params,
    .nparam = HZC_LC_NPARAM,
    .declare = declare,
    .destroy = hzc_linear_coupling_destroy,
    .forces = hzc_linear_coupling_forces,
    .jacobian = hzc_linear_coupling_jacobian,
    .outputs = hzc_linear_coupling_outputs,
    .energy = hzc_linear_coupling_energy,
};
