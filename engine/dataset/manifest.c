/*
 * manifest.c — a dataset folder on disk: creating it (sweep.yaml, dataset.yaml), sweeping the
 * temporary files a crash left, and assembling manifest.csv and timings.csv from the cases'
 * records (one per finished case: its manifest row, then its wall time).
 *
 * Rows are built in growing buffers and records read back with getline: a row is as long as the
 * model's parameters make it, never cut.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dataset_impl.h"
#include "hertz_io.h"
#include "util.h"

/* ---- text buffers --------------------------------------------------------------------------- */

void hzd_put(hzd_buf* b, const char* s, size_t n) {
  if (b->oom) return;
  if (b->len + n + 1 > b->cap) {
    size_t cap = b->cap ? b->cap : 256;
    while (cap < b->len + n + 1) cap *= 2;
    char* ns = realloc(b->s, cap);
    if (!ns) {
      b->oom = 1;
      return;
    }
    b->s = ns;
    b->cap = cap;
  }
  memcpy(b->s + b->len, s, n);
  b->len += n;
  b->s[b->len] = 0;
}

void hzd_puts(hzd_buf* b, const char* s) { hzd_put(b, s, strlen(s)); }

void hzd_printf(hzd_buf* b, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (n < 0) {
    b->oom = 1;
    return;
  }
  char* t = malloc((size_t)n + 1);
  if (!t) {
    b->oom = 1;
    return;
  }
  va_start(ap, fmt);
  vsnprintf(t, (size_t)n + 1, fmt, ap);
  va_end(ap);
  hzd_put(b, t, (size_t)n);
  free(t);
}

void hzd_csv(hzd_buf* b, const char* s) {
  if (!strpbrk(s, ",\"\n")) {
    hzd_puts(b, s);
    return;
  }
  hzd_puts(b, "\"");
  for (const char* c = s; *c; c++) {
    hzd_put(b, c, 1);
    if (*c == '"') hzd_put(b, c, 1); /* "" inside quotes */
  }
  hzd_puts(b, "\"");
}

char* hzd_case_file(const hz_dataset* ds, long k, const char* ext) {
  return hzu_printf("%s/case_%06ld.%s", ds->dir, k, ext);
}

/* The dataset's own names: the manifest's columns and the HDF5 files' root attributes.  A model
 * parameter of one of these names is stored as "param.NAME" (docs/datasets.md 3), so that every
 * existing column keeps its name and meaning and any parameter name works beside them.  A column
 * or attribute added to the dataset is added here. */
static const char* const reserved[] = {
    "case", "file", "status", "fault", "samples", "steps", "rhs_evals", "jac_evals",
    "err_test_fails", "nonlin_conv_fails", "recoveries", "message", "model", "hertz", "fs",
    "t_start", "rtol", "snr_db", "measurement_noise_rms", "measurement_adc_bits", NULL};

char* hzd_column(const char* name) {
  for (int i = 0; reserved[i]; i++)
    if (strcmp(reserved[i], name) == 0) return hzu_printf("param.%s", name);
  return hzu_strdup(name);
}

void hzd_manifest_header(const hz_dataset* ds, hzd_buf* b) {
  hzd_puts(b, "case,file,status,fault");
  for (int i = 0; i < ds->nparam; i++) {
    hzd_puts(b, ",");
    hzd_csv(b, ds->column[i]);
  }
  hzd_puts(b, ",samples,steps,rhs_evals,jac_evals,err_test_fails,nonlin_conv_fails,recoveries,"
             "message\n");
}

/* ---- the folder ----------------------------------------------------------------------------- */

static int mkdirs(const char* d) {
  char* buf = hzu_strdup(d);
  if (!buf) return -1;
  for (char* p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = 0;
      mkdir(buf, 0777);
      *p = '/';
    }
  int rc = mkdir(buf, 0777) && errno != EEXIST ? -1 : 0;
  free(buf);
  return rc;
}

static int exists(const char* p) { return access(p, F_OK) == 0; }

static void remove_stale_temps(const char* dir) {
  DIR* d = opendir(dir);
  if (!d) return;
  struct dirent* e;
  while ((e = readdir(d)))
    if (strstr(e->d_name, ".tmp-")) {
      char* p = hzu_printf("%s/%s", dir, e->d_name);
      if (p) unlink(p);
      free(p);
    }
  closedir(d);
}

/* The sweep's text as the folder's sweep.yaml holds it: whether it equals this sweep's. */
static int same_text(const char* path, const hz_sweep* sw) {
  FILE* f = fopen(path, "rb");
  if (!f) return 0;
  size_t n = sw->text_len, i = 0;
  int c, same = 1;
  while (same && (c = fgetc(f)) != EOF) same = i < n && (unsigned char)sw->text[i++] == c;
  fclose(f);
  return same && i == n;
}

int hz_dataset_prepare(hz_dataset* ds, hz_error* err) {
  if (!ds->dir) return hzu_error(err, HZ_ERR_INPUT, "the dataset has no output folder");
  char* sp = hzu_printf("%s/sweep.yaml", ds->dir);
  char* dp = hzu_printf("%s/dataset.yaml", ds->dir);
  char* abs_model = realpath(ds->sw->model, NULL);
  hzd_buf info = {0};
  hzd_printf(&info,
             "# written by hertz sweep; --merge reads the model from here\nhertz: %s\nmodel: %s\n"
             "cases: %ld\n",
             HZ_VERSION, abs_model ? abs_model : ds->sw->model, ds->sw->ncase);
  hzd_identity_yaml(ds, &info);
  free(abs_model);
  if (!sp || !dp || info.oom) {
    free(sp), free(dp), free(info.s);
    return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  }
  /* a folder that holds a dataset takes only the same sweep (identity.c): resuming another one
   * would mix two sweeps' cases under one manifest */
  int rc = 0, write_info = !exists(dp);
  if (!write_info) {
    int same = hzd_identity_check(ds, dp, 0, err);
    if (same < 0) { /* an earlier hertz's folder: the same sweep file, or nothing */
      if (same_text(sp, ds->sw))
        write_info = 1; /* give it the identity */
      else
        rc = hzu_error(err, HZ_ERR_INPUT,
                       "%s holds a dataset without a sweep identity (made by an earlier hertz) "
                       "whose sweep.yaml differs from this sweep, so this one cannot resume there; "
                       "write this sweep to another folder",
                       ds->dir);
    } else if (same) {
      rc = err && err->code ? err->code : HZ_ERR_INPUT;
    }
  } else if (hzd_has_records(ds->dir)) {
    rc = hzu_error(err, HZ_ERR_INPUT,
                   "%s holds case records but no dataset.yaml: they cannot be told to be this "
                   "sweep's; write this sweep to another folder",
                   ds->dir);
  }
  if (!rc) {
    hz_error e2 = {0};
    int made = mkdirs(ds->dir) == 0 &&
               (exists(sp) || hz_write_file_atomic(sp, ds->sw->text ? ds->sw->text : "",
                                                   ds->sw->text_len, &e2) == 0) &&
               (!write_info || hz_write_file_atomic(dp, info.s, info.len, &e2) == 0);
    if (!made) rc = hzu_error(err, HZ_ERR_IO, "%s: cannot create the dataset folder", ds->dir);
  }
  free(info.s), free(sp), free(dp);
  if (rc) return rc;
  remove_stale_temps(ds->dir);
  return 0;
}

int hz_dataset_case_finished(const hz_dataset* ds, long k) {
  char* rec = ds->dir ? hzd_case_file(ds, k, "rec") : NULL;
  int r = rec && exists(rec);
  free(rec);
  return r;
}

/* ---- the manifest --------------------------------------------------------------------------- */

/* Whether a record's row is case k's: "k,case_k.h5,ok," or "k,,failed,". */
static int own_row(const char* row, long k) {
  char ok[96], failed[48];
  snprintf(ok, sizeof ok, "%ld,case_%06ld.h5,ok,", k, k);
  snprintf(failed, sizeof failed, "%ld,,failed,", k);
  return strncmp(row, ok, strlen(ok)) == 0 || strncmp(row, failed, strlen(failed)) == 0;
}

long hz_dataset_write_manifest(hz_dataset* ds, long shard_i, long shard_n, hz_error* err) {
  if (!ds->dir) return hzu_error(err, HZ_ERR_INPUT, "the dataset has no output folder"), -1;
  char* path = shard_n > 1
                   ? hzu_printf("%s/manifest.shard-%ld-of-%ld.csv", ds->dir, shard_i, shard_n)
                   : hzu_printf("%s/manifest.csv", ds->dir);
  char* tpath = hzu_printf("%s/%s", ds->dir, shard_n > 1 ? "timings.shard.csv" : "timings.csv");
  hzd_buf all = {0}, tim = {0};
  hzd_manifest_header(ds, &all);
  hzd_puts(&tim, "case,wall_s\n");
  long missing = 0, first_missing = -1, foreign = -1;
  char* line = NULL;
  size_t cap = 0;
  for (long k = 0; k < ds->sw->ncase && foreign < 0; k++) {
    if (shard_n > 1 && k % shard_n != shard_i) continue;
    char* rec = hzd_case_file(ds, k, "rec");
    FILE* f = rec ? fopen(rec, "r") : NULL;
    if (f && hzd_too_big(rec, err)) {
      fclose(f);
      free(rec), free(line), free(all.s), free(tim.s), free(path), free(tpath);
      return -1;
    }
    free(rec);
    if (!f) {
      if (!missing++) first_missing = k;
      continue;
    }
    for (int part = 0; part < 2; part++) { /* the row, then the wall time */
      ssize_t n = getline(&line, &cap, f);
      /* the row names its own case and file and nothing else: the manifest never points at a
       * file outside the folder, whoever wrote the records */
      if (!part && (n <= 0 || !own_row(line, k))) foreign = k;
      if (n > 0 && foreign < 0) hzd_put(part ? &tim : &all, line, (size_t)n);
    }
    fclose(f);
  }
  free(line);
  long rc = 0;
  if (foreign >= 0) {
    rc = -1, hzu_error(err, HZ_ERR_INPUT,
                       "%s/case_%06ld.rec: not the record of case %ld (its row must start with "
                       "'%ld,case_%06ld.h5,ok,' or '%ld,,failed,'): the folder was edited",
                       ds->dir, foreign, foreign, foreign, foreign, foreign);
  } else if (!path || !tpath || all.oom || tim.oom) {
    rc = -1, hzu_error(err, HZ_ERR_MEMORY, "%s: out of memory", ds->dir);
  } else if (missing) {
    rc = missing;
    hzu_error(err, HZ_ERR_INPUT, "%s: %ld cases have not run yet (first: case %ld)", ds->dir,
              missing, first_missing);
  } else if (hz_write_file_atomic(path, all.s, all.len, NULL) ||
             hz_write_file_atomic(tpath, tim.s, tim.len, NULL)) {
    rc = -1, hzu_error(err, HZ_ERR_IO, "%s: cannot write", path);
  }
  free(all.s), free(tim.s), free(path), free(tpath);
  return rc;
}
