/*
 * limits.c — untrusted numbers to sizes and counts, and the resource limits.
 *
 * Every double read from a model, sweep, sidecar, data file or the command line that becomes an
 * integer goes through hzu_to_long / hzu_count: converting a double outside the range of the
 * integer type is undefined behaviour in C, and a huge count is a denial of service.  The limits
 * bound the work and memory an input file can ask for; each can be raised with an environment
 * variable (docs/security.md lists them).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "internal.h"

int hzu_to_long(double x, long lo, long hi, long* out) {
  /* the comparisons are done in double: lo and hi are exactly representable for the ranges used
   * here (|v| <= 2^53), and NaN fails every one of them */
  if (!(x >= (double)lo && x <= (double)hi) || x != floor(x)) return -1;
  *out = (long)x;
  return 0;
}

int hzu_count(double x, long hi, long* out) {
  if (!(x >= 0.0) || !isfinite(x)) return -1;
  double r = floor(x + 0.5);
  if (r > (double)hi) return -1;
  *out = (long)r;
  return 0;
}

int hzu_to_seed(double x, uint64_t* out) {
  if (!(x >= 0.0 && x <= 9007199254740992.0) || x != floor(x)) return -1; /* [0, 2^53] */
  *out = (uint64_t)x;
  return 0;
}

int hzu_mul_size(size_t a, size_t b, size_t* out) {
  if (a && b > SIZE_MAX / a) return -1;
  *out = a * b;
  return 0;
}

typedef struct limit_def {
  const char* env;
  long def, max;
} limit_def;

static const limit_def LIMITS[HZU_NLIMIT] = {
    [HZU_LIM_LUA_MEMORY_MB] = {"HERTZ_LUA_MEMORY_MB", 256, 1L << 20},
    [HZU_LIM_LUA_SECONDS] = {"HERTZ_LUA_SECONDS", 60, 1L << 30},
    [HZU_LIM_LUA_MINSTR] = {"HERTZ_LUA_INSTRUCTIONS_M", 200, 1L << 30},
    [HZU_LIM_LIST] = {"HERTZ_MAX_LIST", 10000000L, 1L << 40},
    [HZU_LIM_ELEMENTS] = {"HERTZ_MAX_ELEMENTS", 1000000L, 1L << 30},
    [HZU_LIM_CHANNELS] = {"HERTZ_MAX_CHANNELS", 10000, 1L << 30},
    [HZU_LIM_OUTPUT_MB] = {"HERTZ_MAX_OUTPUT_MB", 4096, 1L << 40},
    [HZU_LIM_CASES] = {"HERTZ_MAX_CASES", 1000000L, 1L << 50},
    [HZU_LIM_OVERRIDES] = {"HERTZ_MAX_OVERRIDES", 10000, 1L << 30},
    [HZU_LIM_COLUMNS] = {"HERTZ_MAX_COLUMNS", 100000L, 1L << 30},
    [HZU_LIM_DATA_MB] = {"HERTZ_MAX_DATA_MB", 4096, 1L << 40},
    [HZU_LIM_DENSE_MB] = {"HERTZ_MAX_DENSE_MB", 2048, 1L << 40},
    [HZU_LIM_MODEL_MB] = {"HERTZ_MAX_MODEL_MB", 4096, 1L << 40},
    [HZU_LIM_LINEAR_GFLOP] = {"HERTZ_MAX_LINEAR_GFLOP", 300, 1L << 40},
};

long hzu_limit(hzu_limit_id id) {
  const limit_def* d = &LIMITS[id];
  const char* s = getenv(d->env);
  if (s && *s) {
    char* end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (!*end && errno == 0 && v > 0 && v <= d->max) return v;
  }
  return d->def;
}

const char* hzu_limit_env(hzu_limit_id id) { return LIMITS[id].env; }
