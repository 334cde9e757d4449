/*
 * figures.h — the gnuplot scripts of hertz's figures (frf, campbell, plot).  A writer takes the
 * names as they came (model, DOF, parameter, element and channel names, paths: any bytes) and
 * numbers; it puts text into the script only through hz_gp_str / hz_gp_path (gnuplot.h), data
 * only as the paths of data files the command wrote, and emits no other command than `set`,
 * `unset` and `plot`.  tests/fuzz/fuzz_plot.c checks that for random names.
 */
#ifndef HZ_FIGURES_H
#define HZ_FIGURES_H

#include <stdio.h>

/* Frequency response: magnitude over phase, with the same frame columns (fixed margins), so
 * that a frequency sits at the same x in both panels, and the natural frequencies dashed. */
typedef struct hz_fig_frf {
  const char* terminal;    /* "pngcairo" or "svg" */
  const char* out;         /* the figure's file */
  const char* data;        /* rows "f_hz magnitude phase_deg" */
  const char* model;       /* the model's name */
  const char *input, *output; /* the DOFs */
  const char *unit, *per;  /* "m/s^2", "N" */
  double lo, hi;           /* the frequency axis, Hz */
  int log_freq;            /* logarithmic frequency axis (lo > 0) */
  const double* modes;     /* natural frequencies, Hz (those outside lo..hi are not drawn) */
  int nmode;
} hz_fig_frf;
int hz_fig_frf_script(FILE* gp, const hz_fig_frf* s);

/* The frame of both FRF panels, in screen fractions (what tests measure on the PNG). */
#define HZ_FIG_FRF_LMARGIN 0.10
#define HZ_FIG_FRF_RMARGIN 0.96

/* Campbell diagram: modes solid, one excitation line per (colour, dash, point) style. */
typedef struct hz_fig_campbell {
  const char* terminal;
  const char* out;
  const char* data;      /* rows "p mode_1..mode_nmode line_1..line_nline", "nan" where absent */
  const char* crossings; /* rows "p f" (ncross of them) */
  const char* failed;    /* rows "p 0" (nfailed of them): the values without an operating point */
  int nfailed;
  const char* title;     /* the model */
  const char* param;     /* the swept parameter, and its unit ("" if none) */
  const char* unit;
  double xmin, xmax, top; /* the axes */
  int npoint, nmode, nline, ncross;
  const char* const* line_name; /* (nline) legend entries */
  double band_lo, band_hi;      /* a shaded band if band_hi > band_lo */
} hz_fig_campbell;
int hz_fig_campbell_script(FILE* gp, const hz_fig_campbell* s);
/* The style of excitation line l (0-based): pairwise distinct for l < HZ_FIG_CAMPBELL_STYLES. */
#define HZ_FIG_CAMPBELL_STYLES 64
void hz_fig_campbell_style(int l, const char** colour, int* dash, int* point);

/* `hertz plot`: waveform, amplitude spectrum, envelope spectrum, one curve per file; the data of
 * file k in DIR/wave<k>.dat, DIR/spec<k>.dat, DIR/env<k>.dat (rows "x y"). */
typedef struct hz_fig_mark {
  const char* text; /* "element.KEY 123.4" */
  double hz;
} hz_fig_mark;
typedef struct hz_fig_signal {
  const char* terminal;
  const char* out;
  const char* dir;
  const char* channel;
  int nfile;
  const char* const* file_label; /* (nfile) legend entries: the files' names */
  const hz_fig_mark* mark;       /* (nmark) marked in the envelope panel */
  int nmark;
  double emax, lo, hi; /* the envelope panel's axis, and the band */
} hz_fig_signal;
int hz_fig_signal_script(FILE* gp, const hz_fig_signal* s);
/* DIR/<what><k>.dat into buf; 0, or -1 if it does not fit */
int hz_fig_signal_data(char* buf, size_t n, const char* dir, const char* what, int k);

/* `hertz plot --trend`: RMS and the envelope amplitude at a frequency against a parameter. */
typedef struct hz_fig_trend {
  const char* terminal;
  const char* out;
  const char* data; /* rows "param rms amplitude", sorted by param */
  const char* channel;
  const char* at;    /* "element.KEY" */
  const char* param; /* the parameter */
  int harmonic;
} hz_fig_trend;
int hz_fig_trend_script(FILE* gp, const hz_fig_trend* s);

#endif
