/*
 * util.c — small pure utilities: strings, errors, growable arrays, a name map, a clock.
 * Nothing here knows about models.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "internal.h"

char* hzu_strdup(const char* s) {
  if (!s) return NULL;
  size_t n = strlen(s) + 1;
  char* p = malloc(n);
  if (p) memcpy(p, s, n);
  return p;
}

char* hzu_printf(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (n < 0) return NULL;
  char* p = malloc((size_t)n + 1);
  if (!p) return NULL;
  va_start(ap, fmt);
  vsnprintf(p, (size_t)n + 1, fmt, ap);
  va_end(ap);
  return p;
}

int hzu_error(hz_error* err, int code, const char* fmt, ...) {
  if (err && err->code == 0) { /* the first error is the one that explains the rest */
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->code = code;
  }
  return code;
}

int hzu_reserve(void* pp, int* cap, int n, size_t sz) {
  void** p = (void**)pp;
  if (n <= *cap) return 0;
  int c = *cap ? *cap : 8;
  while (c < n) c *= 2;
  void* q = realloc(*p, (size_t)c * sz);
  if (!q) return -1;
  memset((char*)q + (size_t)*cap * sz, 0, (size_t)(c - *cap) * sz);
  *p = q;
  *cap = c;
  return 0;
}

int hzu_choice_index(const char* choices, const char* w) {
  if (!choices || !w) return -1;
  size_t wl = strlen(w);
  int i = 0;
  const char* s = choices;
  for (;;) {
    const char* e = strchr(s, '|');
    size_t l = e ? (size_t)(e - s) : strlen(s);
    if (l == wl && strncmp(s, w, l) == 0) return i;
    if (!e) return -1;
    s = e + 1;
    i++;
  }
}

double hzu_wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* FNV-1a: deterministic, no seed, good enough for a few thousand names. */
static uint32_t hash(const char* s) {
  uint32_t h = 2166136261u;
  for (; *s; s++) h = (h ^ (unsigned char)*s) * 16777619u;
  return h;
}

static int map_grow(hzu_map* m) {
  int cap = m->cap ? m->cap * 2 : 64;
  char** key = calloc((size_t)cap, sizeof *key);
  int* val = calloc((size_t)cap, sizeof *val);
  if (!key || !val) {
    free(key);
    free(val);
    return -1;
  }
  for (int i = 0; i < m->cap; i++) {
    if (!m->key[i]) continue;
    uint32_t j = hash(m->key[i]) & (uint32_t)(cap - 1);
    while (key[j]) j = (j + 1) & (uint32_t)(cap - 1);
    key[j] = m->key[i];
    val[j] = m->val[i];
  }
  free(m->key);
  free(m->val);
  m->key = key;
  m->val = val;
  m->cap = cap;
  return 0;
}

int hzu_map_put(hzu_map* m, char* key, int val) {
  if (2 * (m->count + 1) > m->cap && map_grow(m)) return -1;
  uint32_t j = hash(key) & (uint32_t)(m->cap - 1);
  while (m->key[j] && strcmp(m->key[j], key) != 0) j = (j + 1) & (uint32_t)(m->cap - 1);
  if (!m->key[j]) m->count++;
  m->key[j] = key;
  m->val[j] = val;
  return 0;
}

int hzu_map_get(const hzu_map* m, const char* key) {
  if (!m->cap) return -1;
  uint32_t j = hash(key) & (uint32_t)(m->cap - 1);
  while (m->key[j]) {
    if (strcmp(m->key[j], key) == 0) return m->val[j];
    j = (j + 1) & (uint32_t)(m->cap - 1);
  }
  return -1;
}

void hzu_map_free(hzu_map* m) {
  free(m->key);
  free(m->val);
  m->key = NULL;
  m->val = NULL;
  m->cap = m->count = 0;
}

const char* hzu_fmt_double(double v, char* buf, size_t n) {
  /* the shortest %g that reads back to the same double */
  for (int prec = 6; prec <= 17; prec++) {
    snprintf(buf, n, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) break;
  }
  return buf;
}

/* The "known: a, b, c" lists of error messages, built once here.  The names are read at
 * base + i * stride + offset (a char* there); NULL entries are skipped. */
char* hzu_name_list_of(const void* base, int n, size_t stride, size_t offset) {
  size_t len = 1;
  for (int i = 0; i < n; i++) {
    const char* s = *(const char* const*)((const char*)base + (size_t)i * stride + offset);
    if (s) len += strlen(s) + 2;
  }
  char* out = malloc(len);
  if (!out) return NULL;
  size_t k = 0;
  for (int i = 0; i < n; i++) {
    const char* s = *(const char* const*)((const char*)base + (size_t)i * stride + offset);
    if (!s) continue;
    if (k) out[k++] = ',', out[k++] = ' ';
    size_t l = strlen(s);
    memcpy(out + k, s, l);
    k += l;
  }
  out[k] = 0;
  return out;
}

char* hzu_name_list(const char* const* names, int n) {
  if (n < 0) /* NULL-terminated */
    for (n = 0; names && names[n]; n++) {}
  return hzu_name_list_of(names, n, sizeof *names, 0);
}

/* ---- splitmix64 (hertz_element.h) ------------------------------------------------------------ */

uint64_t hze_rng_next(uint64_t* x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double hze_rng_uniform(uint64_t* x) { return (double)(hze_rng_next(x) >> 11) * 0x1.0p-53; }

/* FNV-1a of the tag over the seed, the index mixed in, one step of the generator */
uint64_t hze_rng_seed(uint64_t seed, const char* tag, uint64_t k) {
  uint64_t h = 1469598103934665603ull ^ seed;
  for (const char* c = tag; c && *c; c++) h = (h ^ (unsigned char)*c) * 1099511628211ull;
  uint64_t s = h ^ (k * 0x9e3779b97f4a7c15ull);
  hze_rng_next(&s);
  return s;
}
