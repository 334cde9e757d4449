/*
 * shaft.c — torsional shaft: a linear spring-damper between two rotations (or a rotation and
 * ground).  T = k (theta_a - theta_b) + c (omega_a - omega_b).  physics.md 1 (Kf1/Cf1, Kf2/Cf2).
 */
#include <math.h>

#include "linear_coupling.h"

static const hze_param params[HZC_LC_NPARAM] = {
    [HZC_LC_A] = {"a", HZE_DOF, "", 0, 0, 0, HZE_REQUIRED, NULL, "first DOF (a rotation)", NULL, 0},
    [HZC_LC_B] = {"b", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                 "second DOF, or \"ground\" (default)", NULL, 0},
    [HZC_LC_K] = {"k", HZE_REAL, "N*m/rad", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
                 "torsional stiffness", NULL, 0},
    [HZC_LC_C] = {"c", HZE_REAL, "N*m*s/rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "torsional damping", NULL, 0},
};

static int declare(hze_build* b, void** impl) {
  return hzc_linear_coupling_declare(b, impl, HZE_ANGLE, "torque", "N*m", "rad");
}

const hze_type hze_shaft_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "shaft",
    .doc = "Torsional spring-damper between two rotational DOFs or a rotation and ground.",
    .params = params,
    .nparam = HZC_LC_NPARAM,
    .declare = declare,
    .destroy = hzc_linear_coupling_destroy,
    .forces = hzc_linear_coupling_forces,
    .jacobian = hzc_linear_coupling_jacobian,
    .outputs = hzc_linear_coupling_outputs,
    .energy = hzc_linear_coupling_energy,
};
