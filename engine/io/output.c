/*
 * output.c — channel data files.  CSV prints every value with %.17g so that it reads back to the
 * same double; NPY is format 1.0, little-endian float64, C order, which numpy.load and MATLAB
 * readers take directly.  Both are streamed to "<path>.tmp-<pid>" and renamed on commit.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hertz_io.h"
#include "util.h"

struct hz_writer {
  FILE* f;
  hz_format fmt;
  char* path;
  char* tmp;
  long nsamples, written;
  int ncol;
};

static int ends_with(const char* s, const char* suf) {
  size_t a = strlen(s), b = strlen(suf);
  return a >= b && strcmp(s + a - b, suf) == 0;
}

static int write_npy_header(FILE* f, long rows, int cols) {
  char dict[256];
  int n = snprintf(dict, sizeof dict, "{'descr': '<f8', 'fortran_order': False, 'shape': (%ld, %d), }",
                   rows, cols);
  /* magic(6) + version(2) + len(2) + dict + padding + '\n' is a multiple of 64 */
  int total = 10 + n + 1;
  int pad = (64 - total % 64) % 64;
  uint16_t hl = (uint16_t)(n + pad + 1);
  unsigned char head[10] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, (unsigned char)(hl & 0xff),
                            (unsigned char)(hl >> 8)};
  if (fwrite(head, 1, 10, f) != 10 || fwrite(dict, 1, (size_t)n, f) != (size_t)n) return -1;
  for (int i = 0; i < pad; i++) fputc(' ', f);
  fputc('\n', f);
  return ferror(f) ? -1 : 0;
}

hz_writer* hz_writer_open(const char* path, const hz_model* m, long nsamples, hz_error* err) {
  hz_format fmt;
  if (ends_with(path, ".csv")) fmt = HZ_FORMAT_CSV;
  else if (ends_with(path, ".npy")) fmt = HZ_FORMAT_NPY;
  else {
    hzu_error(err, HZ_ERR_INPUT, "%s: unknown format (use .csv or .npy)", path);
    return NULL;
  }
  if (nsamples < 0) {
    hzu_error(err, HZ_ERR_INPUT, "%s: a negative sample count (%ld)", path, nsamples);
    return NULL;
  }
  /* a channel name with a comma or a line break would shift every column read back */
  for (int k = 0; fmt == HZ_FORMAT_CSV && k < m->nchan; k++)
    if (strpbrk(m->chan_name[k], ",\r\n\"")) {
      hzu_error(err, HZ_ERR_INPUT, "%s: channel name '%s' cannot be a CSV column (no ',', quotes or "
                "line breaks)", path, m->chan_name[k]);
      return NULL;
    }
  hz_writer* w = calloc(1, sizeof *w);
  if (!w) return NULL;
  w->fmt = fmt;
  w->path = hzu_strdup(path);
  w->tmp = hz_temp_name(path);
  w->nsamples = nsamples;
  w->ncol = 1 + m->nchan;
  w->f = w->tmp ? fopen(w->tmp, "wb") : NULL;
  if (!w->f) {
    hzu_error(err, HZ_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
    free(w->path);
    free(w->tmp);
    free(w);
    return NULL;
  }
  int bad = 0;
  if (fmt == HZ_FORMAT_CSV) {
    fputs("t", w->f);
    for (int k = 0; k < m->nchan; k++) fprintf(w->f, ",%s", m->chan_name[k]);
    bad = fputc('\n', w->f) == EOF;
  } else {
    bad = write_npy_header(w->f, nsamples, w->ncol);
  }
  if (bad) {
    hzu_error(err, HZ_ERR_IO, "%s: write failed", path);
    hz_writer_abort(w);
    return NULL;
  }
  return w;
}

int hz_writer_sample(void* user, double t, const double* chan, int nchan) {
  hz_writer* w = user;
  if (w->fmt == HZ_FORMAT_CSV) {
    fprintf(w->f, "%.17g", t);
    for (int k = 0; k < nchan; k++) fprintf(w->f, ",%.17g", chan[k]);
    fputc('\n', w->f);
  } else {
    fwrite(&t, sizeof t, 1, w->f);
    fwrite(chan, sizeof *chan, (size_t)nchan, w->f);
  }
  w->written++;
  return ferror(w->f) ? -1 : 0;
}

void hz_writer_abort(hz_writer* w) {
  if (!w) return;
  if (w->f) fclose(w->f);
  if (w->tmp) unlink(w->tmp);
  free(w->path);
  free(w->tmp);
  free(w);
}

int hz_writer_commit(hz_writer* w, const hz_model* m, const hz_options* o, const hz_data* d,
                     hz_error* err) {
  int rc = 0;
  char* side = hzu_printf("%s.yaml", w->path);
  char* side_tmp = side ? hz_temp_name(side) : NULL;
  if (!side || !side_tmp) rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  if (!rc && w->fmt == HZ_FORMAT_NPY && w->written != w->nsamples)
    rc = hzu_error(err, HZ_ERR_IO, "%s: %ld samples written, %ld announced", w->path, w->written,
                   w->nsamples);
  if (!rc && (fflush(w->f) || ferror(w->f)))
    rc = hzu_error(err, HZ_ERR_IO, "%s: write failed: %s", w->path, strerror(errno));
  if (w->f && fclose(w->f) && !rc) rc = hzu_error(err, HZ_ERR_IO, "%s: close failed", w->path);
  w->f = NULL;
  const char* base = strrchr(w->path, '/');
  if (!rc) rc = hz_write_sidecar(side_tmp, base ? base + 1 : w->path, w->fmt, m, o, d, err);
  if (!rc && rename(w->tmp, w->path))
    rc = hzu_error(err, HZ_ERR_IO, "%s: rename failed: %s", w->path, strerror(errno));
  if (!rc && rename(side_tmp, side))
    rc = hzu_error(err, HZ_ERR_IO, "%s: rename failed: %s", side, strerror(errno));
  if (rc) {
    if (side_tmp) unlink(side_tmp);
    unlink(w->tmp);
  }
  free(side);
  free(side_tmp);
  free(w->path);
  free(w->tmp);
  free(w);
  return rc;
}
