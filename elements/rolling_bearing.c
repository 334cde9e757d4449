/*
 * rolling_bearing.c — the races, pits, Jacobian scatter and characteristic frequencies that the
 * ball and the roller bearing share (rolling_bearing.h).
 */
#include "rolling_bearing.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int hzb_races_bind(hze_build* b, hzb_races* r, int p_inner, int p_outer, int p_shaft,
                   int p_outer_shaft, int p_speed) {
  r->xi = hze_bind_dof(b, p_inner, "x", HZE_FORCED);
  r->yi = hze_bind_dof(b, p_inner, "y", HZE_FORCED);
  r->xo = hze_bind_dof(b, p_outer, "x", HZE_FORCED);
  r->yo = hze_bind_dof(b, p_outer, "y", HZE_FORCED);
  r->th = hze_bind_dof(b, p_shaft, NULL, HZE_READ);
  r->tho = hze_bind_dof(b, p_outer_shaft, NULL, HZE_READ);
  if (r->xi < 0 || r->yi < 0 || r->xo == -2 || r->yo == -2 || r->th == -2 || r->tho == -2) return 1;
  if (r->tho >= 0 && hze_dof_kind_of(b, r->tho) != HZE_ANGLE)
    return hze_fail(b, p_outer_shaft, "must be a rotation");
  r->tho = r->tho >= 0 ? r->tho : -1;
  if (r->th >= 0 && hze_dof_kind_of(b, r->th) != HZE_ANGLE)
    return hze_fail(b, p_shaft, "must be a rotation");
  r->nloc = 2 + (r->xo >= 0) + (r->yo >= 0) + (r->th >= 0) + (r->tho >= 0);
  r->speed = hze_real(b, p_speed);
  return 0;
}

/* Q acts along (c, s) on the outer race and against it on the inner: d(-+Q dir)/d(state), where
 * the direction turns with the shaft at `rate` and with the outer race at 1 - rate. */
void hzb_races_jacobian(const hzb_races* r, double cd, const hzb_load* l, hze_jac* jac) {
  const int n = r->nloc;
  const int rows[4] = {r->xi, r->yi, r->xo, r->yo};
  const double rsign[4] = {-1, -1, 1, 1};
  const int cols[6] = {r->xi, r->yi, r->xo, r->yo, r->th, r->tho};
  double kq = l->kq;
  double dq[6] = {kq * l->c,
                  kq * l->s,
                  -kq * l->c,
                  -kq * l->s,
                  l->kth + cd * l->dvel_dth,
                  l->ktho + cd * l->dvel_dtho};
  double dv[6] = {cd * l->c, cd * l->s, -cd * l->c, -cd * l->s, 0.0, 0.0};
  double dir[4] = {l->c, l->s, l->c, l->s};
  double ddir[4] = {-l->s * l->rate, l->c * l->rate, -l->s * l->rate, l->c * l->rate};
  double oc = 1.0 - l->rate; /* d(element angle) / d(outer race angle) */
  double ddiro[4] = {-l->s * oc, l->c * oc, -l->s * oc, l->c * oc};
  for (int i = 0; i < 4; i++) {
    if (rows[i] < 0) continue;
    double* jq = jac->dfdq + rows[i] * n;
    double* jv = jac->dfdv + rows[i] * n;
    for (int c = 0; c < 6; c++) {
      if (cols[c] < 0) continue;
      jq[cols[c]] += rsign[i] * (dir[i] * dq[c] + (c == 4   ? l->q * ddir[i]
                                                   : c == 5 ? l->q * ddiro[i]
                                                            : 0.0));
      jv[cols[c]] += rsign[i] * dir[i] * dv[c];
    }
  }
}

static int race_of(double field) {
  int race = (int)field;
  return race >= HZB_RACE_ELEMENT ? HZB_RACE_ELEMENT : race;
}

/* the diameter of the circle a pit lies on: the outer raceway, the inner, the element */
static double race_diameter(int race, const hzb_bearing_geometry* g) {
  return race == HZB_RACE_OUTER ? g->dm + g->d : race == HZB_RACE_INNER ? g->dm - g->d : g->d;
}

int hzb_bearing_fits(hze_build* b, int p_n, const hzb_bearing_geometry* g) {
  if (g->n * g->d >= M_PI * g->dm)
    return hze_fail(b, p_n, "%d %ss of %g m do not fit on the pitch circle (%g m)", g->n, g->one,
                    g->d, M_PI * g->dm);
  return 0;
}

int hzb_pits_check(hze_build* b, int p_defects, int stride, const hzb_bearing_geometry* g) {
  int n;
  const double* d = hze_records(b, p_defects, &n);
  if (n > HZB_MAX_PITS)
    return hze_fail(b, p_defects, "at most %d defects, got %d", HZB_MAX_PITS, n);
  for (int i = 0; i < n; i++) {
    const double* r = d + (size_t)i * (size_t)stride;
    int race = race_of(r[HZB_PIT_RACE]);
    double circ = M_PI * race_diameter(race, g);
    if (r[HZB_PIT_WIDTH] >= circ)
      return hze_fail(b, p_defects,
                      "defect %d: width %g m is not smaller than the %s circumference %g m", i + 1,
                      r[HZB_PIT_WIDTH], race == HZB_RACE_ELEMENT ? g->one : "race", circ);
    if (race == HZB_RACE_ELEMENT && r[HZB_PIT_WHICH] > g->n)
      return hze_fail(b, p_defects, "defect %d: %s %d, but the bearing has %d %ss", i + 1, g->one,
                      (int)r[HZB_PIT_WHICH], g->n, g->one);
  }
  return 0;
}

int hzb_pits_build(hze_build* b, int p_defects, int stride, const hzb_bearing_geometry* g,
                   int curvature, int length_field, double length, hzb_pit* pits) {
  int n;
  const double* d = hze_records(b, p_defects, &n);
  if (n > HZB_MAX_PITS) n = HZB_MAX_PITS; /* hzb_pits_check refused more */
  double rb = 0.5 * g->d;
  for (int i = 0; i < n; i++) {
    const double* r = d + (size_t)i * (size_t)stride;
    hzb_pit* p = &pits[i];
    p->race = race_of(r[HZB_PIT_RACE]);
    p->profile = (int)r[HZB_PIT_PROFILE];
    p->which = (int)r[HZB_PIT_WHICH] - 1;
    p->angle = r[HZB_PIT_ANGLE];
    double l = length_field >= 0 ? r[length_field] : 0.0;
    p->frac = l > 0 && l < length ? l / length : 1.0;
    double w = r[HZB_PIT_WIDTH], hw = 0.5 * w;
    double race_d = race_diameter(p->race, g);
    p->half = w / race_d;
    /* the element's sagitta over the chord; physics.md 3.4 (db/2, not H/2) and 10.3 */
    double drop = hw < rb ? rb - sqrt(rb * rb - hw * hw) : rb;
    if (curvature && p->race != HZB_RACE_ELEMENT) {
      double R = 0.5 * race_d, sag = hw < R ? R - sqrt(R * R - hw * hw) : R;
      drop += p->race == HZB_RACE_OUTER ? -sag : sag;
    }
    p->drop = fmin(r[HZB_PIT_DEPTH], fmax(drop, 0.0));
  }
  return n;
}

/* physics.md 3.5; 10.5 is the same with a zero contact angle */
void hzb_bearing_frequencies(hze_meta* m, const hzb_bearing_geometry* g, double gamma, double w) {
  double fr = fabs(w) / (2 * M_PI);
  hze_meta_real(m, "fr", fr, "Hz");
  hze_meta_real(m, "FTF", 0.5 * fr * (1 - gamma), "Hz");
  hze_meta_real(m, "BPFO", 0.5 * g->n * fr * (1 - gamma), "Hz");
  hze_meta_real(m, "BPFI", 0.5 * g->n * fr * (1 + gamma), "Hz");
  hze_meta_real(m, "BSF", g->dm * fr / (2 * g->d) * (1 - gamma * gamma), "Hz");
  hze_meta_real(m, "2BSF", g->dm * fr / g->d * (1 - gamma * gamma), "Hz");
}

void hzb_pits_describe(hze_meta* m, const hzb_pit* pits, int n, const char* element) {
  static const char* profiles[] = {"rect", "halfsine", "step", "edge"};
  const char* races[] = {"outer", "inner", element};
  char buf[512] = "";
  for (int k = 0; k < n; k++) {
    char one[128];
    snprintf(one, sizeof one, "%s%s width-angle %.4g deg, drop %.4g um, at %.4g deg, %s",
             k ? "; " : "", races[pits[k].race], 2 * pits[k].half * 180 / M_PI, pits[k].drop * 1e6,
             pits[k].angle * 180 / M_PI, profiles[pits[k].profile]);
    strncat(buf, one, sizeof buf - strlen(buf) - 1);
  }
  hze_meta_text(m, "defects", n ? buf : "none");
}
