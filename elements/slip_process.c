/*
 * slip_process.c — band-limited random functions of the shaft angle (physics.md 12.1).
 *
 * u(theta) = sum_k A cos(k theta / R + phi_k), k = 1..K, R the period in revolutions, random
 * phases phi_k, A = sqrt(2/K): a flat spectrum from 1/R to K/R shaft orders with an RMS of
 * exactly 1 over the period.  The walk is its integral (each sinusoid integrated exactly, so the
 * table is periodic: every component completes whole cycles); the jitter is u itself.  Values
 * and derivatives at the knots come from a phasor recurrence (one complex multiplication per
 * knot and component), deterministic on every machine with IEEE doubles.
 */
#include "slip_process.h"

#include "hertz_element.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

uint64_t hzb_slip_seed(uint64_t seed, const char* name, uint64_t k) {
  return hze_rng_seed(seed, name, k);
}

static int build(hzb_slip* p, double amp, double corr_revs, uint64_t seed, int integrate) {
  memset(p, 0, sizeof *p);
  if (!(amp > 0) || !(corr_revs > 0)) return 0;
  /* the cumulative walk needs a long period (its wrap is a jump in mean speed, never seen in a
   * run shorter than it); the bounded jitter repeats harmlessly */
  double cutoff = 1.0 / corr_revs; /* shaft orders */
  int revs = integrate ? 2048 : 256;
  int per_rev = (int)ceil(16.0 * cutoff);
  if (per_rev < 4) per_rev = 4;
  if (per_rev > 64) per_rev = 64;
  int K = (int)floor(cutoff * revs);
  if (K < 1) K = 1;
  if (K > revs * per_rev / 4) K = revs * per_rev / 4;
  int n = revs * per_rev;
  p->val = calloc((size_t)n, sizeof *p->val);
  p->der = calloc((size_t)n, sizeof *p->der);
  if (!p->val || !p->der) {
    hzb_slip_free(p);
    return -1;
  }
  p->n = n;
  p->h = 2.0 * M_PI / per_rev;
  p->period = 2.0 * M_PI * revs;
  double A = amp * sqrt(2.0 / K);
  uint64_t g = seed;
  for (int k = 1; k <= K; k++) {
    double kap = (double)k / revs; /* rad^-1 */
    double ph = 2.0 * M_PI * hze_rng_uniform(&g);
    double zr = cos(ph), zi = sin(ph), rr = cos(kap * p->h), ri = sin(kap * p->h);
    double s0 = zi;
    for (int j = 0; j < n; j++) {
      /* z = exp(i (kap theta_j + ph)) */
      if (integrate) {
        p->val[j] += A / kap * (zi - s0);
        p->der[j] += A * zr;
      } else {
        p->val[j] += A * zr;
        p->der[j] -= A * kap * zi;
      }
      double t = zr * rr - zi * ri;
      zi = zr * ri + zi * rr;
      zr = t;
    }
  }
  return 0;
}

int hzb_slip_walk(hzb_slip* p, double slip, double corr_revs, uint64_t seed) {
  int rc = build(p, 1.0, corr_revs, seed, 1);
  if (rc || !p->n) return rc;
  if (!(slip > 0)) {
    hzb_slip_free(p);
    return 0;
  }
  for (int j = 0; j < p->n; j++) p->val[j] *= slip, p->der[j] *= slip;
  return 0;
}

int hzb_slip_jitter(hzb_slip* p, double rms, double corr_revs, uint64_t seed) {
  return build(p, rms, corr_revs, seed, 0);
}

double hzb_slip_eval(const hzb_slip* p, double th, double* d) {
  if (!p->n) {
    *d = 0.0;
    return 0.0;
  }
  double x = th / p->h, fl = floor(x), f = x - fl;
  double jm = fmod(fl, (double)p->n);
  if (jm < 0) jm += p->n;
  int j0 = (int)jm;
  if (j0 >= p->n) j0 = 0; /* fmod rounding at the edge */
  int j1 = j0 + 1 == p->n ? 0 : j0 + 1;
  double y0 = p->val[j0], y1 = p->val[j1], m0 = p->der[j0] * p->h, m1 = p->der[j1] * p->h;
  double f2 = f * f, f3 = f2 * f;
  *d = ((6 * f2 - 6 * f) * (y0 - y1) + (3 * f2 - 4 * f + 1) * m0 + (3 * f2 - 2 * f) * m1) / p->h;
  return (2 * f3 - 3 * f2 + 1) * y0 + (f3 - 2 * f2 + f) * m0 + (-2 * f3 + 3 * f2) * y1 +
         (f3 - f2) * m1;
}

void hzb_slip_free(hzb_slip* p) {
  free(p->val);
  free(p->der);
  memset(p, 0, sizeof *p);
}
