/*
 * hertz_io.h — runs on disk: writing channel data (CSV or NPY) and the YAML sidecar, reading
 * them back, and writing any file atomically.
 *
 * Nothing is half-written: data and sidecar go to temporary names next to their targets and are
 * renamed into place only by hz_writer_commit; hz_writer_abort removes them.
 */
#ifndef HERTZ_IO_H
#define HERTZ_IO_H

#include <stdio.h>

#include "hertz.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hz_format { HZ_FORMAT_CSV = 0, HZ_FORMAT_NPY = 1 } hz_format;

typedef struct hz_writer hz_writer;

/* The format follows the extension: .csv (header row, first column t in s) or .npy (float64,
 * shape (samples, 1 + channels), column 0 = t).  nsamples must be known for NPY. */
hz_writer* hz_writer_open(const char* path, const hz_model* m, long nsamples, hz_error* err);
/* An hz_sample_fn: pass the writer as `user` to hz_run. */
int hz_writer_sample(void* writer, double t, const double* chan, int nchan);
/* Writes the sidecar "<path>.yaml", then renames both into place. */
int hz_writer_commit(hz_writer* w, const hz_model* m, const hz_options* o, const hz_data* d,
                     hz_error* err);
void hz_writer_abort(hz_writer* w);

/* The sidecar alone (used by hz_writer_commit): model, every parameter's value, solver
 * settings and statistics, channels, element metadata. */
int hz_write_sidecar(const char* path, const char* data_file, hz_format fmt, const hz_model* m,
                     const hz_options* o, const hz_data* d, hz_error* err);

/* HDF5: one file of 1-D float64 datasets, `t` and one per channel (with a `unit` attribute),
 * and attributes on the root group (labels, parameters, sampling).  Written to a temporary name
 * and renamed; no object timestamps, so the same content gives the same bytes.  Serialised
 * internally: callable from several threads. */
typedef struct hz_attr {
  const char* key;
  const char* text; /* a string attribute, or NULL for a number */
  double num;
} hz_attr;
int hz_h5_write(const char* path, int nchan, const char* const* names, const char* const* units,
                long n, const double* t, const double* data /* n x nchan */, const hz_attr* attrs,
                int nattr, hz_error* err);

/* ---- reading runs back --------------------------------------------------------------------- */

/* A data file written by hz_writer: CSV (names from its header) or NPY (names from the sidecar's
 * data.columns). */
typedef struct hz_run_file {
  long nrow;
  int ncol;
  char** col; /* (ncol) column names, col[0] = "t" */
  double* v;  /* (nrow x ncol) */
} hz_run_file;

int hz_run_file_read(const char* path, hz_run_file* rf, hz_error* err);
int hz_run_file_column(const hz_run_file* rf, const char* name); /* -1 if absent */
void hz_run_file_free(hz_run_file* rf);
/* One channel of a data file: its samples (malloc'ed, *n of them), the first time and the sample
 * rate from the `t` column (t0 may be NULL); 0, or non-zero with err filled (no such file or
 * channel, fewer than 2 samples). */
int hz_run_file_channel(const char* path, const char* chan, double** x, long* n, double* t0,
                        double* fs, hz_error* err);

/* The sidecar, read back.  Every node's type is checked: a list or a mapping where a value is
 * expected is an error naming the file, the line and the key.  Keys that are absent stay
 * NULL / 0 / NaN; what a caller requires is its own business (see `hertz run --from`). */
typedef struct hz_sidecar_fact {
  char* elem;   /* element name */
  char* key;    /* "BPFO", "defects", ... */
  char* text;   /* a text fact, or NULL for a number */
  double value; /* a number */
  char* unit;   /* its unit, "" if none */
} hz_sidecar_fact;

typedef struct hz_sidecar {
  char* path;
  char* hertz;                              /* version that wrote it */
  char* model_name, *model_file, *model_abspath;
  int has_parameters;                       /* a `parameters` mapping is present */
  int nparam;
  char** param_name;                        /* (nparam) as written: readable as --set NAME=VALUE */
  char** param_value;
  char* data_file;
  char* data_format;                        /* "csv" or "npy" */
  int ncolumn;
  char** column;                            /* (ncolumn) data.columns, "t" first */
  int has_solver;                           /* a `solver` mapping is present */
  char* integrator, *linear_solver, *jacobian;
  char* start;                              /* "initial" or "static", NULL if absent */
  double rtol, t_end, settle, fs;           /* NaN if absent */
  long max_steps;                           /* -1 if absent */
  double atol[HZ_NKIND];                    /* 0 if absent */
  int nfact;
  hz_sidecar_fact* fact;                    /* (nfact) element metadata, in file order */
} hz_sidecar;

/* 0, or HZ_ERR_IO (cannot open) / HZ_ERR_INPUT (not YAML, a wrong type) with err filled. */
int hz_sidecar_read(const char* path, hz_sidecar* out, hz_error* err);
void hz_sidecar_free(hz_sidecar* s);
/* The value of parameter `name` in a sidecar, or NULL. */
const char* hz_sidecar_param(const hz_sidecar* s, const char* name);

/* ---- writing a file atomically -------------------------------------------------------------- */

/* Write to `f`, then commit: the file appears under `path` complete, or not at all (abort, a
 * write error, a crash: the temporary "<path>.tmp-<pid>" is removed, or swept later). */
typedef struct hz_atomic_file {
  FILE* f;
  char* tmp;
  char* path;
} hz_atomic_file;
int hz_atomic_open(hz_atomic_file* a, const char* path, hz_error* err);
int hz_atomic_commit(hz_atomic_file* a, hz_error* err);
void hz_atomic_abort(hz_atomic_file* a);
/* The whole file at once. */
int hz_write_file_atomic(const char* path, const char* data, size_t n, hz_error* err);
/* "<path>.tmp-<pid>", malloc'ed: the temporary name the writers above and hz_writer use. */
char* hz_temp_name(const char* path);

const char* hz_kind_name(hz_state_kind k);

#ifdef __cplusplus
}
#endif
#endif
