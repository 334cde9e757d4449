/*
 * body.c — point mass / planar rigid body: creates the DOFs "<name>.x", "<name>.y",
 * "<name>.theta" (any subset, in the order given) with a diagonal mass.  It applies no force;
 * its kinetic energy is counted by the engine from the DOF masses.  physics.md 1.
 *
 * `position = {x, y}` is the body's nominal centre in the plane (m).  The body itself does not use
 * it: its DOFs are displacements from there.  Elements that need the layout (a gear mesh's centre
 * line, a pin at a point of another body) receive it through the Lua handle, `h.position`, which
 * the DSL copies into their `<param>_position` (physics.md 2.6).
 */
#include <math.h>
#include <string.h>

#include "hertz_element.h"

enum { P_MASS, P_INERTIA, P_DOFS, P_POSITION, NPARAM };

static const hze_param params[NPARAM] = {
    [P_MASS] = {"mass", HZE_REAL, "kg", 0.0, 0.0, HUGE_VAL, 0, NULL,
                "mass carried by the translational DOFs", NULL, 0},
    [P_INERTIA] = {"inertia", HZE_REAL, "kg*m^2", 0.0, 0.0, HUGE_VAL, 0, NULL,
                   "polar moment of inertia carried by the rotational DOFs", NULL, 0},
    [P_DOFS] = {"dofs", HZE_STRINGS, "", 0.0, 0.0, 0.0, 0, NULL,
                "DOFs to create: x, y, z translate; theta, phi, psi rotate (default x, y, theta)", NULL, 0},
    [P_POSITION] = {"position", HZE_REALS, "m", 0.0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                    "nominal centre {x, y} in the plane, for the elements that need the layout", NULL, 0},
};

static int is_rotation(const char* s) {
  return strcmp(s, "theta") == 0 || strcmp(s, "phi") == 0 || strcmp(s, "psi") == 0;
}
static int is_translation(const char* s) {
  return strcmp(s, "x") == 0 || strcmp(s, "y") == 0 || strcmp(s, "z") == 0;
}

static int declare(hze_build* b, void** impl) {
  static const char* fallback[] = {"x", "y", "theta"};
  int n = 0;
  hze_string_at(b, P_DOFS, 0, &n);
  int use_default = !hze_is_set(b, P_DOFS);
  if (!use_default && n == 0) return hze_fail(b, P_DOFS, "lists no DOF");
  if (use_default) n = 3;
  for (int i = 0; i < n; i++) {
    int dummy;
    const char* s = use_default ? fallback[i] : hze_string_at(b, P_DOFS, i, &dummy);
    if (is_rotation(s)) {
      if (!(hze_real(b, P_INERTIA) > 0))
        return hze_fail(b, P_INERTIA, "must be > 0 for the rotational DOF '%s'", s);
      if (hze_new_dof(b, s, HZE_ANGLE, hze_real(b, P_INERTIA)) < 0) return 1;
    } else if (is_translation(s)) {
      if (!(hze_real(b, P_MASS) > 0))
        return hze_fail(b, P_MASS, "must be > 0 for the translational DOF '%s'", s);
      if (hze_new_dof(b, s, HZE_DISPLACEMENT, hze_real(b, P_MASS)) < 0) return 1;
    } else {
      return hze_fail(b, P_DOFS, "unknown DOF '%s' (x, y, z translate; theta, phi, psi rotate)", s);
    }
  }
  if (hze_is_set(b, P_POSITION)) {
    int np = 0;
    const double* xy = hze_reals(b, P_POSITION, &np);
    if (np != 2 || !isfinite(xy[0]) || !isfinite(xy[1]))
      return hze_fail(b, P_POSITION, "must be {x, y}: two finite numbers (m), got %d", np);
  }
  *impl = NULL;
  return 0;
}

const hze_type hze_body_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "body",
    .doc = "Point mass or planar rigid body; creates its DOFs with a diagonal mass.",
    .params = params,
    .nparam = NPARAM,
    .flags = HZE_TYPE_CREATES_DOFS,
    .declare = declare,
};
