/*
 * atomic.c — write a file so that it is either absent or complete: the text goes to a temporary
 * name next to the target ("<path>.tmp-<pid>", so that a dataset folder can sweep away what a
 * crash left) and is renamed into place once closed without error.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hertz_io.h"
#include "util.h"

char* hz_temp_name(const char* path) { return hzu_printf("%s.tmp-%ld", path, (long)getpid()); }

int hz_atomic_open(hz_atomic_file* a, const char* path, hz_error* err) {
  memset(a, 0, sizeof *a);
  a->path = hzu_strdup(path);
  a->tmp = path ? hz_temp_name(path) : NULL;
  if (!a->path || !a->tmp) {
    hz_atomic_abort(a);
    return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  }
  a->f = fopen(a->tmp, "wb");
  if (!a->f) {
    int rc = hzu_error(err, HZ_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
    hz_atomic_abort(a);
    return rc;
  }
  return 0;
}

int hz_atomic_commit(hz_atomic_file* a, hz_error* err) {
  int bad = !a->f || ferror(a->f);
  if (a->f && fclose(a->f)) bad = 1;
  a->f = NULL;
  if (!bad && rename(a->tmp, a->path) == 0) {
    free(a->tmp), free(a->path);
    memset(a, 0, sizeof *a);
    return 0;
  }
  int rc = hzu_error(err, HZ_ERR_IO, "%s: write failed", a->path ? a->path : "?");
  hz_atomic_abort(a);
  return rc;
}

void hz_atomic_abort(hz_atomic_file* a) {
  if (a->f) fclose(a->f);
  if (a->tmp) unlink(a->tmp);
  free(a->tmp);
  free(a->path);
  memset(a, 0, sizeof *a);
}

int hz_write_file_atomic(const char* path, const char* data, size_t n, hz_error* err) {
  hz_atomic_file a;
  int rc = hz_atomic_open(&a, path, err);
  if (rc) return rc;
  if (n && fwrite(data, 1, n, a.f) != n) {
    hz_atomic_abort(&a);
    return hzu_error(err, HZ_ERR_IO, "%s: write failed", path);
  }
  return hz_atomic_commit(&a, err);
}
