/*
 * state.c — the layout of the state vector y = [q | v | z | lambda] (hertz.h): the kind and the
 * name of each state, and the per-state tolerances the integrators weight their errors with.
 *
 * Tolerances.  The weight of state i is 1 / (rtol * |y_i| + atol_i), except for angles, which are
 * weighted absolutely: a shaft angle grows by ~150 rad per second at 1500 rpm, and a relative
 * tolerance on it would allow errors far larger than the micron-scale mesh deflections that
 * depend on it.  atol_i defaults to rtol * hz_atol_scale(kind of i); an element state's default
 * is rtol times the scale its element declared.
 */
#include <math.h>
#include <stdio.h>

#include "internal.h"

double hz_atol_scale(hz_state_kind kind) {
  /* typical smallest meaningful magnitude of each kind of state in a machine-vibration model:
   * bearing and mesh deflections are microns, angles matter at the mrad level for meshing */
  static const double scale[HZ_NKIND] = {1e-6, 1e-3, 1e-3, 1e-1, 1.0};
  return (kind >= 0 && kind < HZ_NKIND) ? scale[kind] : 1.0;
}

double hze_atol_scale(hze_dof_kind kind, int velocity) {
  int ang = kind == HZE_ANGLE;
  return hz_atol_scale(velocity ? (ang ? HZ_KIND_ANGULAR_VELOCITY : HZ_KIND_VELOCITY)
                                : (ang ? HZ_KIND_ANGLE : HZ_KIND_DISPLACEMENT));
}

hz_state_kind hz_state_kind_of(const hz_model* m, int i) {
  int nd = m->ndof;
  if (i >= m->lamadr) return HZ_KIND_MULTIPLIER;
  if (i >= m->zadr) return HZ_KIND_ELEMENT;
  int j = i % nd;
  int ang = m->dof_kind[j] == HZE_ANGLE;
  if (i < nd) return ang ? HZ_KIND_ANGLE : HZ_KIND_DISPLACEMENT;
  return ang ? HZ_KIND_ANGULAR_VELOCITY : HZ_KIND_VELOCITY;
}

const char* hz_state_name(const hz_model* m, int i, char* buf, int n) {
  int nd = m->ndof;
  if (i < 0 || i >= m->nstate) {
    snprintf(buf, (size_t)n, "state %d", i);
  } else if (i < 2 * nd) {
    snprintf(buf, (size_t)n, "%s[%s]", i < nd ? "q" : "v", m->dof_name[i % nd]);
  } else if (i < m->lamadr) {
    snprintf(buf, (size_t)n, "z[%s]", m->z_name[i - m->zadr]);
  } else {
    int k = i - m->lamadr;
    const char* who = "?";
    for (int e = 0; e < m->nelem; e++)
      if (k >= m->elem_conadr[e] && k < m->elem_conadr[e] + m->elem_connum[e])
        who = m->elem_name[e];
    snprintf(buf, (size_t)n, "lambda[%s]", who);
  }
  return buf;
}

void hz_tolerances(const hz_model* m, const hz_options* o, hz_data* d) {
  double atol[HZ_NKIND];
  for (int k = 0; k < HZ_NKIND; k++)
    atol[k] = o->atol[k] > 0 ? o->atol[k] : o->rtol * hz_atol_scale((hz_state_kind)k);
  for (int i = 0; i < m->nstate; i++) {
    hz_state_kind k = hz_state_kind_of(m, i);
    d->tol_rel[i] = k == HZ_KIND_ANGLE ? 0.0 : o->rtol;
    d->tol_abs[i] = k == HZ_KIND_ELEMENT ? o->rtol * m->z_scale[i - m->zadr] : atol[k];
  }
}

/* called before every step: per-state tolerances, no branches */
void hz_error_weights(const hz_model* m, const hz_data* d, const double* y, double* w) {
  for (int i = 0; i < m->nstate; i++) w[i] = 1.0 / (d->tol_rel[i] * fabs(y[i]) + d->tol_abs[i]);
}
