/*
 * dataset_impl.h — what the dataset engine's files share (engine/dataset/): the bound dataset,
 * a growing text buffer, and the folder and manifest helpers of manifest.c.
 */
#ifndef HZ_DATASET_IMPL_H
#define HZ_DATASET_IMPL_H

#include <pthread.h>
#include <stdatomic.h>

#include "hertz_dataset.h"

struct hz_dataset {
  const hz_sweep* sw;
  hz_dataset_options o;
  char* dir; /* o.out_dir, owned */
  /* from the model at its defaults: declared parameter names, and which of them are labels */
  int nparam;
  char** param;  /* (nparam) */
  int* is_label; /* (nparam) */
  char** column; /* (nparam) the name in the manifest and the HDF5 attributes (hzd_column) */
  int* ptype;    /* (nparam) hz_param_type at the defaults */
  int* selector; /* (nparam) a choice that can be "none": a fault selector */
  char** pdefault; /* (nparam) the declared default, as text */
  /* the sweep's identity (identity.c): components and the SHA-256 of them all */
  char** id_key;
  char** id_val;
  int nid;
  char id_hex[65];
  long* cases;   /* (ncases) the shard's case ids */
  long ncases;
  /* the pool */
  const long* queue;
  long nqueue, next, done, failed;
  int validate_only;
  long first_bad; /* lowest case that does not validate, -1 */
  hz_error first_err;
  pthread_mutex_t lock;
  atomic_int stop; /* the cancel callback said so: sticky, seen by every thread */
};

/* A growing string; `oom` sticks after a failed allocation (then s may be NULL). */
typedef struct hzd_buf {
  char* s;
  size_t len, cap;
  int oom;
} hzd_buf;
void hzd_put(hzd_buf* b, const char* s, size_t n);
void hzd_puts(hzd_buf* b, const char* s);
void hzd_printf(hzd_buf* b, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
/* A CSV field: quoted (with "" for ") when it holds a comma, a quote or a newline. */
void hzd_csv(hzd_buf* b, const char* s);

/* "DIR/case_000042.rec" and friends, malloc'ed. */
char* hzd_case_file(const hz_dataset* ds, long k, const char* ext);
/* The name under which parameter `name` is stored in the manifest and in the HDF5 files' root
 * attributes (malloc'ed): the name itself, or "param.NAME" when it is one of the dataset's own
 * columns or attributes (case, file, status, fault, ..., model, fs, ...). */
char* hzd_column(const char* name);
/* The manifest's header row. */
void hzd_manifest_header(const hz_dataset* ds, hzd_buf* b);
int hzd_cancelled(hz_dataset* ds);

/* The sweep's identity (identity.c), from the sweep and the model's declarations at defaults. */
struct hz_spec;
int hzd_identity_build(hz_dataset* ds, const struct hz_spec* spec, hz_error* err);
/* dataset.yaml's lines for it: identity, then its components under `sweep:`. */
void hzd_identity_yaml(const hz_dataset* ds, hzd_buf* b);
/* 0 when the dataset.yaml at path has this identity; an error naming the components that differ
 * (worded for a merge when `merging`); -1 (err untouched) when it has no identity (made by an
 * earlier hertz). */
int hzd_identity_check(const hz_dataset* ds, const char* path, int merging, hz_error* err);
/* An error when the file at path is larger than the limit for files read back (data MiB). */
int hzd_too_big(const char* path, hz_error* err);
/* Whether dir holds any case record (case_*.rec). */
int hzd_has_records(const char* dir);

#endif
