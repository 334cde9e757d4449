/*
 * util.h — the engine's small utilities (hzu_*): strings, error messages, number conversion of
 * untrusted values, resource limits, a name map.  Every layer of the engine may use them (io/,
 * dataset/ and analysis/ included); the core's private structures are in internal.h.  Elements
 * do not: they see only include/hertz_element.h.
 */
#ifndef HZ_UTIL_H
#define HZ_UTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include "hertz.h"

/* ---- utilities (engine/core/util.c) ---------------------------------------------------------- */

char* hzu_strdup(const char* s);
char* hzu_printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
int hzu_error(hz_error* err, int code, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
/* Grow *p (element size sz) so that it holds at least n; returns 0, or -1 out of memory. */
int hzu_reserve(void* pp, int* cap, int n, size_t sz);
/* Split "a|b|c"; index of word w, or -1. */
int hzu_choice_index(const char* choices, const char* w);
double hzu_wall_seconds(void);
/* Shortest decimal that reads back to v exactly; buf >= 32 bytes. */
const char* hzu_fmt_double(double v, char* buf, size_t n);

/* "a, b, c": the names of an error message's "(known: ...)" list, malloc'ed (NULL out of memory).
 * hzu_name_list takes an array of n names (n < 0: NULL-terminated); hzu_name_list_of reads the
 * char* at base + i * stride + offset, for arrays of structs. */
char* hzu_name_list(const char* const* names, int n);
char* hzu_name_list_of(const void* base, int n, size_t stride, size_t offset);
/* Untrusted doubles to integers (engine/core/limits.c); 0, or -1 (and *out untouched) when x is
 * NaN, infinite, out of range or (hzu_to_long, hzu_to_seed) not a whole number. */
int hzu_to_long(double x, long lo, long hi, long* out);
int hzu_count(double x, long hi, long* out); /* floor(x + 0.5) in [0, hi] */
int hzu_to_seed(double x, uint64_t* out);     /* a whole number in [0, 2^53] */
int hzu_mul_size(size_t a, size_t b, size_t* out); /* a * b, -1 on overflow */
/* Resource limits, each raised by an environment variable (docs/security.md). */
typedef enum hzu_limit_id {
  HZU_LIM_LUA_MEMORY_MB, /* Lua heap plus what the model file makes the engine allocate */
  HZU_LIM_LUA_SECONDS,   /* wall clock of a model file */
  HZU_LIM_LUA_MINSTR,    /* Lua VM instructions, millions */
  HZU_LIM_LIST,          /* entries of one list read from Lua, or handled by a table function */
  HZU_LIM_ELEMENTS,      /* elements in a model */
  HZU_LIM_CHANNELS,      /* channels in a model or a sweep */
  HZU_LIM_OUTPUT_MB,     /* samples x (channels + 1) x 8 bytes of one run */
  HZU_LIM_CASES,         /* cases in a sweep */
  HZU_LIM_OVERRIDES,     /* set + axes entries in a sweep */
  HZU_LIM_COLUMNS,       /* columns of a CSV or NPY data file */
  HZU_LIM_DATA_MB,       /* size of a data file read back */
  HZU_LIM_DENSE_MB,      /* the dense linear solver's matrix */
  HZU_LIM_MODEL_MB,      /* what compiling one model allocates: pattern, slots, element tables */
  HZU_LIM_LINEAR_GFLOP,  /* estimated work of one linear analysis (dense eigen-solve, FRF) */
  HZU_NLIMIT
} hzu_limit_id;
long hzu_limit(hzu_limit_id id);
const char* hzu_limit_env(hzu_limit_id id);

/* String -> int map (open addressing), for DOF and element names. */
typedef struct hzu_map {
  char** key;  /* (cap) borrowed pointers */
  int* val;    /* (cap) */
  int cap, count;
} hzu_map;
int hzu_map_put(hzu_map* m, char* key, int val); /* -1 on OOM; replaces an existing key */
int hzu_map_get(const hzu_map* m, const char* key); /* -1 if absent */
void hzu_map_free(hzu_map* m);

#endif
