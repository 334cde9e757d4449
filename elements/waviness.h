/*
 * waviness.h — the random waviness and roughness of a rolling bearing's raceway or rolling
 * element (physics.md 15.4): a periodic function of the angle around it, sum of the orders
 * l = 2..lmax with amplitudes proportional to 1/l and random phases, scaled to an exact RMS.
 * Tabulated once (hzb_slip's knots, cubic Hermite, exact derivative), so the right-hand side
 * evaluates it without allocating or drawing anything.
 */
#ifndef HZ_WAVINESS_H
#define HZ_WAVINESS_H

#include <stdint.h>

#include "slip_process.h"

/* Builds w(phi), period 2 pi, RMS `rms` (m) over the period, orders 2..lmax (lmax >= 2).
 * rms <= 0 leaves it off (evaluates to 0).  Returns 0, or -1 when out of memory. */
int hzb_waviness(hzb_slip* p, double rms, int lmax, uint64_t seed);

#endif
