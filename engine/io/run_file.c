/*
 * run_file.c — reading a run's data file back (hertz_io.h).  NPY files carry no names: they come
 * from the sidecar's data.columns.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <limits.h>
#include <string.h>
#include <sys/stat.h>

#include "hertz_io.h"
#include "util.h"

void hz_run_file_free(hz_run_file* rf) {
  for (int c = 0; rf->col && c < rf->ncol; c++) free(rf->col[c]);
  free(rf->col);
  free(rf->v);
  memset(rf, 0, sizeof *rf);
}

int hz_run_file_column(const hz_run_file* rf, const char* name) {
  for (int c = 0; c < rf->ncol; c++)
    if (strcmp(rf->col[c], name) == 0) return c;
  return -1;
}

/* Data files are from strangers too: every size is checked before it is used, the columns and
 * the bytes read are bounded (HERTZ_MAX_COLUMNS, HERTZ_MAX_DATA_MB), and memory grows with what
 * the file holds, never with what its header claims. */
static int too_big(const char* path, long ncol, hz_error* err) {
  return hzu_error(err, HZ_ERR_INPUT, "%s: %s%ld columns, above the limit of %ld (raise it with %s)",
                   path, ncol < 0 ? "more than " : "", ncol < 0 ? -ncol - 1 : ncol,
                   hzu_limit(HZU_LIM_COLUMNS), hzu_limit_env(HZU_LIM_COLUMNS));
}

static int read_csv(FILE* f, const char* path, hz_run_file* rf, hz_error* err) {
  char* line = NULL;
  size_t cap = 0;
  if (getline(&line, &cap, f) <= 0) {
    free(line);
    return hzu_error(err, HZ_ERR_IO, "%s: empty file", path);
  }
  line[strcspn(line, "\r\n")] = 0;
  int ccap = 0;
  long maxcol = hzu_limit(HZU_LIM_COLUMNS);
  for (char* tok = strtok(line, ","); tok; tok = strtok(NULL, ",")) {
    if (rf->ncol >= maxcol) {
      free(line);
      return too_big(path, -(long)rf->ncol - 1, err); /* "more than ncol" */
    }
    char* name = hzu_strdup(tok);
    if (!name || hzu_reserve(&rf->col, &ccap, rf->ncol + 1, sizeof *rf->col)) {
      free(name);
      free(line);
      return hzu_error(err, HZ_ERR_MEMORY, "out of memory reading %s", path);
    }
    rf->col[rf->ncol++] = name;
  }
  if (!rf->ncol) {
    free(line);
    return hzu_error(err, HZ_ERR_INPUT, "%s: no columns in the header", path);
  }
  /* rows grow geometrically from ~64 KiB, so a wide header costs nothing up front */
  size_t maxcells = ((size_t)hzu_limit(HZU_LIM_DATA_MB) << 20) / sizeof *rf->v;
  size_t ncol = (size_t)rf->ncol, vcap = 0;
  while (getline(&line, &cap, f) > 0) {
    if ((size_t)rf->nrow == vcap) {
      size_t want = vcap ? 2 * vcap : (8192 / ncol + 1);
      size_t cells;
      if (hzu_mul_size(want, ncol, &cells) || cells > maxcells) {
        if (vcap * ncol < maxcells) want = maxcells / ncol, cells = want * ncol;
        if (want <= vcap) {
          free(line);
          return hzu_error(err, HZ_ERR_INPUT, "%s: more than %zu values exceed the limit of %ld MiB "
                           "(raise it with %s)", path, maxcells, hzu_limit(HZU_LIM_DATA_MB),
                           hzu_limit_env(HZU_LIM_DATA_MB));
        }
      }
      double* nv = realloc(rf->v, cells * sizeof *nv);
      if (!nv) {
        free(line);
        return hzu_error(err, HZ_ERR_MEMORY, "out of memory reading %s", path);
      }
      rf->v = nv;
      vcap = want;
    }
    char* s = line;
    for (size_t c = 0; c < ncol; c++) {
      char* end;
      rf->v[(size_t)rf->nrow * ncol + c] = strtod(s, &end);
      if (end == s) {
        free(line);
        return hzu_error(err, HZ_ERR_IO, "%s: row %ld, column %zu is not a number", path,
                         rf->nrow + 2, c + 1);
      }
      s = *end == ',' ? end + 1 : end;
    }
    rf->nrow++;
  }
  free(line);
  return 0;
}

static int npy_columns(const char* path, hz_run_file* rf) {
  rf->col = calloc((size_t)rf->ncol, sizeof *rf->col);
  if (!rf->col) return -1;
  char* side = hzu_printf("%s.yaml", path);
  hz_sidecar sc;
  hz_error e2 = {0};
  if (side && hz_sidecar_read(side, &sc, &e2) == 0) { /* no sidecar, or a bad one: col1, col2.. */
    for (int c = 0; c < sc.ncolumn && c < rf->ncol; c++) rf->col[c] = hzu_strdup(sc.column[c]);
    hz_sidecar_free(&sc);
  }
  free(side);
  for (int c = 0; c < rf->ncol; c++)
    if (!rf->col[c]) rf->col[c] = c ? hzu_printf("col%d", c) : hzu_strdup("t");
  return 0;
}

/* NPY format 1.0/2.0: magic, version, header length (2 or 4 bytes, little-endian), a Python
 * dict literal with descr, fortran_order and shape; then the data, C order. */
static int read_npy(FILE* f, const char* path, hz_run_file* rf, hz_error* err) {
  unsigned char head[12];
  if (fread(head, 1, 10, f) != 10 || head[0] != 0x93 || memcmp(head + 1, "NUMPY", 5) != 0)
    return hzu_error(err, HZ_ERR_IO, "%s: not an NPY file", path);
  size_t hl = (size_t)head[8] | (size_t)head[9] << 8, pre = 10;
  if (head[6] == 2 || head[6] == 3) {
    if (fread(head + 10, 1, 2, f) != 2) return hzu_error(err, HZ_ERR_IO, "%s: truncated NPY header", path);
    hl |= (size_t)head[10] << 16 | (size_t)head[11] << 24;
    pre = 12;
  } else if (head[6] != 1) {
    return hzu_error(err, HZ_ERR_IO, "%s: unknown NPY version %d", path, head[6]);
  }
  char dict[4096];
  if (hl == 0 || hl >= sizeof dict) return hzu_error(err, HZ_ERR_IO, "%s: NPY header of %zu bytes (at most %zu)", path, hl, sizeof dict - 1);
  if (fread(dict, 1, hl, f) != hl) return hzu_error(err, HZ_ERR_IO, "%s: truncated NPY header", path);
  dict[hl] = 0;
  if (strlen(dict) != hl) return hzu_error(err, HZ_ERR_IO, "%s: bad NPY header (a NUL byte)", path);
  char* shape = strstr(dict, "'shape':");
  char* fo = strstr(dict, "'fortran_order':");
  if (!strstr(dict, "'descr': '<f8'") || !shape)
    return hzu_error(err, HZ_ERR_IO, "%s: expected a 2-D float64 array ('<f8')", path);
  if (fo && strncmp(fo + strlen("'fortran_order':"), " False", 6) != 0)
    return hzu_error(err, HZ_ERR_IO, "%s: Fortran-ordered NPY arrays are not supported", path);
  /* the shape: exactly two non-negative integers, parsed by hand (sscanf's %ld overflows) */
  const char* q = shape + strlen("'shape':");
  while (*q == ' ') q++;
  if (*q++ != '(') return hzu_error(err, HZ_ERR_IO, "%s: bad NPY shape", path);
  long dim[3];
  int nd = 0;
  for (;;) {
    while (*q == ' ') q++;
    if (*q == ')') break;
    if (nd == 3 || *q < '0' || *q > '9') return hzu_error(err, HZ_ERR_IO, "%s: bad NPY shape (expected (rows, columns))", path);
    long v = 0;
    for (; *q >= '0' && *q <= '9'; q++) {
      if (v > (LONG_MAX - 9) / 10) return hzu_error(err, HZ_ERR_IO, "%s: NPY shape out of range", path);
      v = 10 * v + (*q - '0');
    }
    dim[nd++] = v;
    while (*q == ' ') q++;
    if (*q == ',') q++;
  }
  if (nd != 2) return hzu_error(err, HZ_ERR_IO, "%s: expected a 2-D array, got %d dimensions", path, nd);
  long rows = dim[0], cols = dim[1];
  if (cols < 1 || cols > hzu_limit(HZU_LIM_COLUMNS))
    return cols < 1 ? hzu_error(err, HZ_ERR_IO, "%s: an NPY array with no columns", path) : too_big(path, cols, err);
  size_t cells, bytes;
  if (hzu_mul_size((size_t)rows, (size_t)cols, &cells) || hzu_mul_size(cells, sizeof(double), &bytes) ||
      bytes > ((size_t)hzu_limit(HZU_LIM_DATA_MB) << 20))
    return hzu_error(err, HZ_ERR_INPUT, "%s: an NPY array of %ld x %ld values exceeds the limit of "
                     "%ld MiB (raise it with %s)", path, rows, cols, hzu_limit(HZU_LIM_DATA_MB),
                     hzu_limit_env(HZU_LIM_DATA_MB));
  /* the file must hold exactly that much data: checked before allocating */
  struct stat st;
  if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) &&
      (st.st_size < 0 || (size_t)st.st_size != pre + hl + bytes))
    return hzu_error(err, HZ_ERR_IO, "%s: truncated NPY data (%lld bytes of data, the header "
                     "announces %zu)", path, (long long)st.st_size - (long long)(pre + hl), bytes);
  rf->v = malloc(bytes ? bytes : 1);
  if (!rf->v) return hzu_error(err, HZ_ERR_MEMORY, "out of memory reading %s", path);
  if (fread(rf->v, sizeof *rf->v, cells, f) != cells)
    return hzu_error(err, HZ_ERR_IO, "%s: truncated NPY data", path);
  rf->nrow = rows;
  rf->ncol = (int)cols;
  return npy_columns(path, rf) ? hzu_error(err, HZ_ERR_MEMORY, "out of memory") : 0;
}

int hz_run_file_channel(const char* path, const char* chan, double** x, long* n, double* t0,
                        double* fs, hz_error* err) {
  hz_run_file rf;
  *x = NULL;
  if (hz_run_file_read(path, &rf, err)) return HZ_ERR_IO;
  int c = hz_run_file_column(&rf, chan);
  int rc = 0;
  if (c < 0) rc = hzu_error(err, HZ_ERR_INPUT, "%s has no channel '%s'", path, chan);
  else if (rf.nrow < 2) rc = hzu_error(err, HZ_ERR_INPUT, "%s: too few samples", path);
  if (!rc) {
    *x = malloc((size_t)rf.nrow * sizeof **x);
    if (!*x) rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  }
  if (!rc) {
    for (long i = 0; i < rf.nrow; i++) (*x)[i] = rf.v[i * rf.ncol + c];
    *n = rf.nrow;
    *fs = 1.0 / (rf.v[rf.ncol] - rf.v[0]);
    if (!(*fs > 0) || !isfinite(*fs)) {
      free(*x), *x = NULL;
      rc = hzu_error(err, HZ_ERR_INPUT, "%s: the first column (time) does not increase: t = %g, %g",
                     path, rf.v[0], rf.v[rf.ncol]);
    }
    if (t0) *t0 = rf.v[0];
  }
  hz_run_file_free(&rf);
  return rc;
}

int hz_run_file_read(const char* path, hz_run_file* rf, hz_error* err) {
  memset(rf, 0, sizeof *rf);
  FILE* f = fopen(path, "rb");
  if (!f) return hzu_error(err, HZ_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  size_t n = strlen(path);
  int rc = n > 4 && strcmp(path + n - 4, ".npy") == 0 ? read_npy(f, path, rf, err)
                                                       : read_csv(f, path, rf, err);
  fclose(f);
  if (rc) hz_run_file_free(rf);
  return rc;
}
