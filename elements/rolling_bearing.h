/*
 * rolling_bearing.h — what the ball and the roller bearing share: the races they bind, the
 * localized pits on the races or on a rolling element, the force and Jacobian of one element's
 * load on the races, and the characteristic frequencies (physics.md 3, 10, 13.3).
 *
 * Each bearing keeps its own contact law (Hertzian point contact, 3.1; Palmgren line contact,
 * 10.1), its cage slip and its per-element kernel; these helpers carry the geometry and the
 * bookkeeping around them, so that the two cannot drift apart.
 */
#ifndef HZ_ROLLING_BEARING_H
#define HZ_ROLLING_BEARING_H

#include <math.h>

#include "hertz_element.h"

#define HZB_MAX_PITS 16

/* an angle brought into [-pi, pi) */
static inline double hzb_wrap_angle(double a) {
  return a - 2.0 * M_PI * floor((a + M_PI) / (2.0 * M_PI));
}

/* The two races.  The inner race rides on a body (x, y) turned by a shaft rotation; the outer
 * race sits in a body or in ground and may turn itself (a planet's bearing, physics.md 13.3). */
typedef struct hzb_races {
  int xi, yi;   /* inner-race body, local DOFs */
  int xo, yo;   /* outer-race body, local DOFs, HZE_GROUND for ground */
  int th;       /* shaft rotation carrying the inner race, -1 when absent (turns at `speed`) */
  int tho;      /* outer-race rotation, -1 when the outer race does not turn */
  int nloc;     /* local DOFs bound: the Jacobian's row length */
  double speed; /* shaft speed without a shaft DOF, rad/s */
} hzb_races;

/* Binds the races from the parameters inner, outer, shaft, outer_shaft and speed (their
 * indices).  Returns 0, or 1 after hze_fail. */
int hzb_races_bind(hze_build* b, hzb_races* r, int p_inner, int p_outer, int p_shaft,
                   int p_outer_shaft, int p_speed);

/* The shaft angle and the outer race's angle (0 when it does not turn). */
static inline double hzb_races_shaft(const hzb_races* r, const hze_eval* ev) {
  return r->th >= 0 ? ev->q[r->th] : r->speed * ev->t;
}
static inline double hzb_races_outer(const hzb_races* r, const hze_eval* ev) {
  return r->tho >= 0 ? ev->q[r->tho] : 0.0;
}

/* The inner race's displacement and velocity relative to the outer's. */
static inline void hzb_races_relative(const hzb_races* r, const hze_eval* ev, double* dx,
                                      double* dy, double* dvx, double* dvy) {
  *dx = ev->q[r->xi] - (r->xo >= 0 ? ev->q[r->xo] : 0.0);
  *dy = ev->q[r->yi] - (r->yo >= 0 ? ev->q[r->yo] : 0.0);
  *dvx = ev->v[r->xi] - (r->xo >= 0 ? ev->v[r->xo] : 0.0);
  *dvy = ev->v[r->yi] - (r->yo >= 0 ? ev->v[r->yo] : 0.0);
}

/* (fx, fy), the sum of the elements' loads, pushes the outer race and the inner race back. */
static inline void hzb_races_push(const hzb_races* r, double* f, double fx, double fy) {
  f[r->xi] -= fx;
  f[r->yi] -= fy;
  if (r->xo >= 0) f[r->xo] += fx;
  if (r->yo >= 0) f[r->yo] += fy;
}

/* One rolling element's load q along (c, s) = (cos phi, sin phi) on the races, differentiated.
 * kq = dQ/d(delta) of the elastic law; kth, ktho its derivatives through the deflection with
 * respect to the shaft and outer-race angles; cd the contact damping; dvel_dth, dvel_dtho the
 * derivatives of the approach velocity; rate = d phi / d theta_s (the element's angle moves by
 * 1 - rate per outer-race radian). */
typedef struct hzb_load {
  double c, s, rate, q, kq, kth, ktho, dvel_dth, dvel_dtho;
} hzb_load;

void hzb_races_jacobian(const hzb_races* r, double cd, const hzb_load* l, hze_jac* jac);

/* ---- localized pits (physics.md 3.4, 10.3) ------------------------------------------------ */

enum { HZB_RACE_OUTER, HZB_RACE_INNER, HZB_RACE_ELEMENT };
enum { HZB_PROFILE_RECT, HZB_PROFILE_HALFSINE, HZB_PROFILE_STEP, HZB_PROFILE_EDGE };

/* The fields of one defect record, in this order in both bearings' `defects` (the roller's adds
 * `length`); `race` values past "inner" all name the rolling element. */
enum { HZB_PIT_RACE, HZB_PIT_WIDTH, HZB_PIT_DEPTH, HZB_PIT_ANGLE, HZB_PIT_PROFILE, HZB_PIT_WHICH };

typedef struct hzb_pit {
  int race, profile;
  int which;    /* the rolling element it is on (0-based), for HZB_RACE_ELEMENT */
  double half;  /* angular half-width on the race (or on the element) */
  double drop;  /* Delta, m */
  double angle; /* centre: outer race fixed, inner race at t = 0, element's spin phase */
  double frac;  /* the part of the element's length over the pit, (0, 1] (rollers) */
} hzb_pit;

typedef struct hzb_bearing_geometry {
  int n;           /* rolling elements */
  double d, dm;    /* element and pitch diameters, m */
  const char* one; /* "ball", "roller": what the messages call an element */
} hzb_bearing_geometry;

/* Checks that the n elements fit side by side on the pitch circle (n d < pi dm); the error names
 * parameter p_n. */
int hzb_bearing_fits(hze_build* b, int p_n, const hzb_bearing_geometry* g);

/* Checks the records of parameter p_defects (stride fields each): at most HZB_MAX_PITS, each
 * narrower than its race's (or element's) circumference, on an element that exists. */
int hzb_pits_check(hze_build* b, int p_defects, int stride, const hzb_bearing_geometry* g);

/* Builds the pits: the angular half-width and the drop, the sagitta of the element's section
 * over the pit's chord, less the outer race's own sagitta or plus the inner's with `curvature`,
 * and at most the depth.  length_field >= 0 names the field of the pit's axial extent over an
 * element of length `length` (its frac); -1: across the whole element.  Returns the count. */
int hzb_pits_build(hze_build* b, int p_defects, int stride, const hzb_bearing_geometry* g,
                   int curvature, int length_field, double length, hzb_pit* pits);

/* Where pit p is under element i at angle phi, rate dphi/dtheta_s: offsets from the pit's centre
 * (two for a pit on the element, facing the outer race and the inner one) into off, the rate at
 * which they move per shaft radian into *rate.  th, tho: the shaft and outer-race angles; spin,
 * spin_rate: the element's spin phase and its rate.  Returns the number of offsets, 0 when the
 * pit is on another element. */
static inline int hzb_pit_offsets(const hzb_pit* p, int i, double phi, double dphi, double th,
                                  double tho, double spin, double spin_rate, double off[2],
                                  double* rate) {
  if (p->race == HZB_RACE_OUTER) {
    off[0] = hzb_wrap_angle(phi - p->angle - tho);
    *rate = dphi;
    return 1;
  }
  if (p->race == HZB_RACE_INNER) {
    off[0] = hzb_wrap_angle(phi - p->angle - th);
    *rate = dphi - 1.0;
    return 1;
  }
  if (i != p->which) return 0;
  double psi = spin + p->angle;        /* spin phase of the pit on the element */
  off[0] = hzb_wrap_angle(psi);        /* facing the outer race */
  off[1] = hzb_wrap_angle(psi - M_PI); /* facing the inner race */
  *rate = spin_rate;
  return 2;
}

/* The `rect` pit's edges (physics.md 3.4): the drop rises from 0 to Delta across a ramp of
 * +-HZB_PIT_EDGE times the half-width about each edge, by the C1 smoothstep 3u^2 - 2u^3.  A true
 * step is a jump of the contact force in time that an implicit integrator can only pass by
 * shrinking its step to picoseconds, and not always within its error-test budget; the ramp
 * (symmetric about the edge, so the pit's width and the area under its drop are the step's)
 * lasts 0.1 % of the pass over the pit, far below any output sample interval.  `step` keeps the
 * true step. */
#define HZB_PIT_EDGE 0.001

/* The drop of pit p at offset x from its centre (moving at `rate` per shaft radian) into *h and
 * its shaft-angle derivative into *dh.  Returns 0, leaving both alone, when x is off the pit. */
static inline int hzb_pit_depth(const hzb_pit* p, double x, double rate, double* h, double* dh) {
  if (p->profile == HZB_PROFILE_RECT) {
    double w = HZB_PIT_EDGE * p->half, ax = fabs(x);
    if (ax >= p->half + w) return 0;
    if (ax <= p->half - w) {
      *h = p->drop;
      *dh = 0.0;
      return 1;
    }
    double u = (p->half + w - ax) / (2.0 * w); /* 0 at the outer end of the ramp, 1 inside */
    *h = p->drop * u * u * (3.0 - 2.0 * u);
    *dh = p->drop * 6.0 * u * (1.0 - u) * (x > 0 ? -1.0 : 1.0) / (2.0 * w) * rate;
    return 1;
  }
  if (fabs(x) > p->half) return 0;
  if (p->profile == HZB_PROFILE_STEP) { /* the reference paper's true step, for comparison */
    *h = p->drop;
    *dh = 0.0;
  } else if (p->profile == HZB_PROFILE_EDGE) {
    /* entry and exit (physics.md 15.2): the element rolls off the entry edge, its centre on a
     * parabola from zero slope, to the full drop at the exit edge, where it is re-stressed at
     * once.  The entry is the edge met first, whichever way the pit moves under the element. */
    double u = (rate >= 0 ? x + p->half : p->half - x) / (2.0 * p->half);
    *h = p->drop * u * u;
    *dh = p->drop * u * (rate >= 0 ? rate : -rate) / p->half;
  } else { /* half-sine: continuous across the pit's edges */
    double a = 0.5 * M_PI / p->half;
    *h = p->drop * cos(a * x);
    *dh = -p->drop * a * sin(a * x) * rate;
  }
  return 1;
}

/* The fields the sidecar shows: fr, FTF, BPFO, BPFI, BSF, 2BSF at a relative shaft speed w
 * (physics.md 3.5, 10.5), and the pits in words. */
void hzb_bearing_frequencies(hze_meta* m, const hzb_bearing_geometry* g, double gamma, double w);
void hzb_pits_describe(hze_meta* m, const hzb_pit* pits, int n, const char* element);

#endif
