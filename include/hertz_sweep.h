/*
 * hertz_sweep.h — parameter sweeps described in YAML, expanded into cases.
 *
 *   model: models/gearbox_24dof.lua
 *   set: {load_Nm: 20}                       # fixed overrides
 *   sim: {settle: 0.2, t_end: 1.0, fs: 20000, channels: [sensor]}
 *   axes:                                    # full factorial, first axis slowest
 *     defect: [none, outer, inner]
 *     defect_width_mm: {range: [0.2, 1.0, 0.4]}
 *     speed_rpm: {uniform: [1000, 2000], count: 2}
 *   seed: 1
 *   noise: {snr_db: 30}                      # or {rms: 0.05, color: pink}: an absolute floor
 *   adc: {bits: 16, range: 100}              # quantisation, step range / 2^bits
 *
 * Case k (0-based) takes, for each axis, the value its index in the factorial gives.  Random axes
 * are drawn once, when the file is read, from a generator seeded by `seed` and the axis name:
 * the same file gives the same cases on every machine and whatever the number of workers.
 */
#ifndef HERTZ_SWEEP_H
#define HERTZ_SWEEP_H

#include <stddef.h>
#include <stdint.h>

#include "hertz.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hz_sweep_axis {
  char* name;     /* a declared model parameter */
  int n;
  char** values;  /* (n) as --set values */
  int line, col;  /* where the axis is in the file */
} hz_sweep_axis;

typedef struct hz_sweep {
  char* path;        /* the sweep file */
  char* model;       /* model file, resolved relative to the sweep file */
  int nset;
  char** set_name;   /* (nset) fixed overrides */
  char** set_value;
  int* set_line;
  int naxis;
  hz_sweep_axis* axis;
  long ncase;
  /* sim */
  double settle, duration, fs, rtol; /* <= 0: the model's defaults; duration: sim.t_end */
  int solver, linsol;                /* -1: default */
  int nchan;
  char** chan;                       /* channels to store (0: all the model's) */
  int chan_line;
  /* measurement */
  uint64_t seed;
  int noise;                         /* additive white Gaussian noise */
  double snr_db;
  uint64_t noise_seed;
  int band;                          /* sensor band limit */
  double band_lo, band_hi;
  double noise_rms;                  /* absolute noise floor, channel units (noise: {rms}) */
  int noise_color;                   /* hz_noise_color (noise: {color: white|pink|band}) */
  double noise_lo, noise_hi;         /* noise: {band: [lo, hi]} (pink: lo only) */
  int adc_bits;                      /* adc: {bits, range}; 0: none */
  double adc_range;
  /* labels: parameters that describe the fault (default: names with defect, spall, fault) */
  int nlabel;
  char** label;
  /* the sweep's text as read (a dataset keeps a copy of it) */
  char* text;
  size_t text_len;
} hz_sweep;

int hz_sweep_load(const char* path, hz_sweep* s, hz_error* err);
void hz_sweep_free(hz_sweep* s);

/* The overrides of case k: the fixed set, then each axis's value; returns the count written
 * (nset + naxis).  Strings are borrowed from s. */
int hz_sweep_case(const hz_sweep* s, long k, hz_override* out);

/* The measurement chain a sweep describes (hertz_measure.h). */
struct hz_measure;
void hz_sweep_measure(const hz_sweep* s, struct hz_measure* m);

/* Deterministic 64-bit generator (splitmix64), and a normal deviate from it. */
uint64_t hz_rng_next(uint64_t* state);
double hz_rng_uniform(uint64_t* state); /* [0, 1) */
double hz_rng_normal(uint64_t* state);
uint64_t hz_rng_seed(uint64_t seed, const char* tag, uint64_t k);

#ifdef __cplusplus
}
#endif
#endif
