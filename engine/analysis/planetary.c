/*
 * planetary.c — the characteristic frequencies of a model's planetary sets (physics.md 13.6).
 *
 * A planetary set is the gear meshes that turn with one carrier: the sun is the pinion of the
 * external meshes, the ring the gear of the internal ones, the planets the others.  Rates come
 * from the model's initial velocities (its operating speed).
 */
#include <math.h>
#include <string.h>

#include "hertz_analysis.h"
#include "util.h"

/* A gear mesh that turns with a carrier (hze_type.mesh), its members and carrier as global DOF
 * indices (-1: ground): 1, or 0 for any other element. */
typedef struct carried {
  int pinion, gear, carrier, z_pinion, z_gear, internal;
} carried;

static int global_of(const hz_model* m, int e, int local) {
  return local >= 0 && local < m->elem_locnum[e] ? m->loc_dof[m->elem_locadr[e] + local] : -1;
}

static int carried_mesh(const hz_model* m, int e, carried* c) {
  const hze_type* ty = m->elem_type[e];
  hze_mesh h;
  if (!ty->mesh || !ty->mesh(m->elem_impl[e], &h) || h.carrier < 0) return 0;
  c->pinion = global_of(m, e, h.pinion), c->gear = global_of(m, e, h.gear);
  c->carrier = global_of(m, e, h.carrier);
  c->z_pinion = h.z_pinion, c->z_gear = h.z_gear, c->internal = h.internal;
  return c->carrier >= 0;
}

int hz_planetary_sets(const hz_model* m, hz_planetary_set* out, int max) {
  int n = 0;
  const double tau = 2.0 * M_PI;
  for (int e = 0; e < m->nelem; e++) {
    carried ce;
    if (!carried_mesh(m, e, &ce)) continue;
    int carrier = ce.carrier, first = 1;
    for (int k = 0; k < e && first; k++) { /* each carrier once */
      carried ck;
      if (carried_mesh(m, k, &ck) && ck.carrier == carrier) first = 0;
    }
    if (!first) continue;
    int sun = -1, ring = -1, zs = 0, zr = 0, nsun = 0, nring = 0, planet = -1;
    for (int k = e; k < m->nelem; k++) {
      carried ck;
      if (!carried_mesh(m, k, &ck) || ck.carrier != carrier) continue;
      if (ck.internal) ring = ck.gear, zr = ck.z_gear, nring++, planet = ck.pinion;
      else sun = ck.pinion, zs = ck.z_pinion, nsun++, planet = ck.gear;
    }
    if (n < max) {
      hz_planetary_set* p = &out[n];
      memset(p, 0, sizeof *p);
      p->carrier = m->dof_name[carrier];
      p->planets = nsun > nring ? nsun : nring;
      p->has_sun = sun >= 0, p->has_ring = ring >= 0, p->has_planet = planet >= 0;
      p->carrier_hz = m->v0[carrier] / tau;
      p->sun_hz = sun >= 0 ? m->v0[sun] / tau : 0.0;
      p->ring_hz = ring >= 0 ? m->v0[ring] / tau : 0.0;
      p->planet_hz = planet >= 0 ? m->v0[planet] / tau : 0.0;
      double fc = p->carrier_hz;
      p->mesh_hz = sun >= 0 ? zs * fabs(p->sun_hz - fc) : zr * fabs(p->ring_hz - fc);
      p->planet_rel_hz = p->planet_hz - fc;
      p->planet_pass_hz = p->planets * fabs(fc - p->ring_hz);
      p->sun_fault_hz = p->planets * fabs(p->sun_hz - fc);
      p->planet_fault_hz = fabs(p->planet_hz - fc);
      p->ring_fault_hz = p->planets * fabs(p->ring_hz - fc);
    }
    n++;
  }
  return n;
}
