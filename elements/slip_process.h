/*
 * slip_process.h — random, smooth functions of a shaft angle for rolling-element slip
 * (physics.md 12.1).  Built once at compile time into a periodic table of values and derivatives
 * at knots; evaluated by cubic Hermite interpolation, so the function is C1, its derivative is
 * exact for the interpolant (the Jacobian agrees with the forces), nothing allocates and nothing
 * random happens in the right-hand side.
 *
 *   hzb_slip_walk   psi(theta) = slip * integral_0^theta u, with u band-limited noise of RMS 1:
 *                   the cage's random phase wander (a band-limited random walk)
 *   hzb_slip_jitter w(theta), band-limited noise of RMS `rms`: one ball's bounded wander in its
 *                   cage pocket
 *
 * Both are periodic in theta (period reported in p->period); the same seed gives bit-identical
 * tables.  A zeroed hzb_slip (or one built with slip/rms 0) evaluates to 0.
 */
#ifndef HZ_SLIP_PROCESS_H
#define HZ_SLIP_PROCESS_H

#include <stdint.h>

typedef struct hzb_slip {
  int n;         /* knots over one period; 0: the process is off */
  double h;      /* knot spacing, rad of shaft angle */
  double period; /* n * h, rad */
  double* val;   /* (n) the function at the knots */
  double* der;   /* (n) its derivative with respect to the shaft angle at the knots */
} hzb_slip;

/* Cumulative slip: u is flat-spectrum noise between 1/period and 1/corr_revs shaft orders.
 * Returns 0, or -1 when out of memory. */
int hzb_slip_walk(hzb_slip* p, double slip, double corr_revs, uint64_t seed);
/* Bounded jitter with the same spectrum shape. */
int hzb_slip_jitter(hzb_slip* p, double rms, double corr_revs, uint64_t seed);
/* Value at shaft angle th (any sign, any size); *d = its derivative d/dth. */
double hzb_slip_eval(const hzb_slip* p, double th, double* d);
void hzb_slip_free(hzb_slip* p);
/* A seed for one process of one element: the user's seed, the element's name, an index. */
uint64_t hzb_slip_seed(uint64_t seed, const char* name, uint64_t k);

#endif
