/*
 * waviness.c — random raceway and rolling-element waviness (physics.md 15.4).
 *
 * w(phi) = sum_{l=2..L} a_l cos(l phi + p_l),  a_l = A / l,  A such that the RMS over a turn,
 * sqrt(sum a_l^2 / 2), is exactly `rms`; the phases p_l from splitmix64.  The values and exact
 * derivatives at 8 L knots a turn come from a phasor recurrence per order (no sin/cos per knot).
 */
#include "waviness.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hertz_element.h"

int hzb_waviness(hzb_slip* p, double rms, int lmax, uint64_t seed) {
  memset(p, 0, sizeof *p);
  if (!(rms > 0) || lmax < 2) return 0;
  int per_rev = 8 * lmax;
  p->val = calloc((size_t)per_rev, sizeof *p->val);
  p->der = calloc((size_t)per_rev, sizeof *p->der);
  if (!p->val || !p->der) {
    hzb_slip_free(p);
    return -1;
  }
  p->n = per_rev;
  p->h = 2.0 * M_PI / per_rev;
  p->period = 2.0 * M_PI;
  double s2 = 0.0;
  for (int l = 2; l <= lmax; l++) s2 += 1.0 / ((double)l * l);
  double A = rms * sqrt(2.0 / s2);
  uint64_t g = seed;
  for (int l = 2; l <= lmax; l++) {
    double a = A / l, ph = 2.0 * M_PI * hze_rng_uniform(&g);
    double zr = cos(ph), zi = sin(ph), rr = cos(l * p->h), ri = sin(l * p->h);
    for (int j = 0; j < per_rev; j++) { /* z = exp(i (l phi_j + ph)) */
      p->val[j] += a * zr;
      p->der[j] -= a * l * zi;
      double t = zr * rr - zi * ri;
      zi = zr * ri + zi * rr;
      zr = t;
    }
  }
  return 0;
}
