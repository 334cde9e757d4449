/*
 * test_util.h — the few helpers hertz's C tests share: checks that print what was expected and
 * what came out, loading a model by path relative to the source tree, and collecting a run's
 * channels into memory.  Each test ends with the plain "N passed, N failed" line.
 */
#ifndef HZ_TEST_UTIL_H
#define HZ_TEST_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hertz.h"

static int hzt_passed, hzt_failed;

#define CHECK(cond, ...)                                          \
  do {                                                            \
    if (cond) {                                                   \
      hzt_passed++;                                               \
    } else {                                                      \
      hzt_failed++;                                               \
      fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);        \
      fprintf(stderr, __VA_ARGS__);                               \
      fputc('\n', stderr);                                        \
    }                                                             \
  } while (0)

/* |got - want| <= rel * |want| */
#define CHECK_REL(got, want, rel, what)                                                         \
  do {                                                                                          \
    double g_ = (got), w_ = (want);                                                             \
    CHECK(fabs(g_ - w_) <= (rel)*fabs(w_), "%s: got %.9g, want %.9g (rel. tol %g, off %.3g)", \
          what, g_, w_, (double)(rel), fabs(g_ - w_) / fabs(w_));                              \
    if (fabs(g_ - w_) <= (rel)*fabs(w_))                                                        \
      printf("  ok  %-52s %.9g (want %.9g)\n", what, g_, w_);                                   \
  } while (0)

static inline int hzt_finish(void) {
  printf("%d passed, %d failed\n", hzt_passed, hzt_failed);
  return hzt_failed ? 1 : 0;
}

static inline char* hzt_path(const char* rel) {
  static char buf[8][1024];
  static int k;
  char* b = buf[k++ % 8];
  snprintf(b, 1024, "%s/%s", HZ_SOURCE_DIR, rel);
  return b;
}

/* Load and compile a model; aborts the test (exit 1) with the message if that fails. */
static inline hz_model* hzt_model(const char* rel, const hz_override* sets, int nset) {
  hz_error err = {0};
  hz_spec* s = hz_load_lua(hzt_path(rel), sets, nset, &err);
  hz_model* m = s ? hz_compile(s, &err) : NULL;
  hz_spec_free(s);
  if (!m) {
    fprintf(stderr, "FAIL: cannot load %s: %s\n", rel, err.msg);
    exit(1);
  }
  return m;
}

typedef struct hzt_series {
  long n, cap;
  int nchan;
  double* t;
  double* v; /* n x nchan */
} hzt_series;

static inline int hzt_collect(void* user, double t, const double* chan, int nchan) {
  hzt_series* s = user;
  if (s->n == s->cap) {
    s->cap = s->cap ? 2 * s->cap : 1024;
    s->t = realloc(s->t, (size_t)s->cap * sizeof *s->t);
    s->v = realloc(s->v, (size_t)s->cap * (size_t)nchan * sizeof *s->v);
  }
  s->nchan = nchan;
  s->t[s->n] = t;
  memcpy(s->v + s->n * nchan, chan, (size_t)nchan * sizeof *chan);
  s->n++;
  return 0;
}

static inline void hzt_series_free(hzt_series* s) {
  free(s->t);
  free(s->v);
  memset(s, 0, sizeof *s);
}

static inline double hzt_at(const hzt_series* s, long i, int c) { return s->v[i * s->nchan + c]; }

/* Run m with o, collecting every channel; aborts on failure. */
static inline hzt_series hzt_run(const hz_model* m, const hz_options* o) {
  hzt_series s = {0};
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  if (!d || hz_run(m, d, o, hzt_collect, &s, &err)) {
    fprintf(stderr, "FAIL: run of %s failed: %s\n", m->name, err.msg);
    exit(1);
  }
  hz_data_free(d);
  return s;
}

static inline int hzt_channel(const hz_model* m, const char* name) {
  for (int k = 0; k < m->nchan; k++)
    if (strcmp(m->chan_name[k], name) == 0) return k;
  fprintf(stderr, "FAIL: model %s has no channel %s\n", m->name, name);
  exit(1);
}

/* Times of upward zero crossings of channel c, linearly interpolated; returns the count. */
static inline int hzt_up_crossings(const hzt_series* s, int c, double* out, int max) {
  int n = 0;
  for (long i = 1; i < s->n && n < max; i++) {
    double a = hzt_at(s, i - 1, c), b = hzt_at(s, i, c);
    if (a < 0 && b >= 0) out[n++] = s->t[i - 1] + (s->t[i] - s->t[i - 1]) * (-a) / (b - a);
  }
  return n;
}

/* Mean period from upward zero crossings. */
static inline double hzt_period(const hzt_series* s, int c) {
  double tz[4096];
  int n = hzt_up_crossings(s, c, tz, 4096);
  return n >= 2 ? (tz[n - 1] - tz[0]) / (n - 1) : NAN;
}

#endif
