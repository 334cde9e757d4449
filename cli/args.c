/*
 * args.c — the numbers of the command line: one parser for every numeric flag of every command.
 *
 * A number is the whole argument: digits, sign, decimal point and exponent only, so "2.5x",
 * " 3", "", "nan", "inf", "0x10" and "1e400" (out of range) are refused rather than read in part
 * or converted (a double outside the range of an int is undefined behaviour in C).  A count is a
 * number with no fraction ("1e6" is a count, "2.5" is not) inside the flag's range.  Each
 * failure prints one line naming the command, the flag, what it expects and what it got, and
 * returns non-zero; the caller exits with status 1.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* The number spanning s[0..len) (len < 0: to the end), or -1. */
static int read_number(const char* s, long len, double* out) {
  if (!s) return -1;
  size_t n = len < 0 ? strlen(s) : (size_t)len;
  if (n == 0 || n > 64) return -1;
  char buf[72];
  for (size_t i = 0; i < n; i++) {
    char c = s[i];
    if (!((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E'))
      return -1;
    buf[i] = c;
  }
  buf[n] = 0;
  char* end = NULL;
  errno = 0;
  double v = strtod(buf, &end);
  if (end != buf + n || errno == ERANGE || !isfinite(v)) return -1;
  *out = v;
  return 0;
}

static void bound_text(char* b, size_t nb, double lo, double hi, int open_lo) {
  if (lo == -HUGE_VAL && hi == HUGE_VAL)
    snprintf(b, nb, "a finite number");
  else if (hi == HUGE_VAL)
    snprintf(b, nb, "a number %s %.10g", open_lo ? ">" : ">=", lo);
  else if (lo == -HUGE_VAL)
    snprintf(b, nb, "a number <= %.10g", hi);
  else if (open_lo)
    snprintf(b, nb, "a number > %.10g and <= %.10g", lo, hi);
  else
    snprintf(b, nb, "a number from %.10g to %.10g", lo, hi);
}

/* The argument as the message shows it: one line, at most 120 bytes of it, every byte outside
 * printable ASCII written as \xNN (an argument may hold anything). */
static void put_shown(FILE* f, const char* s) {
  int n = 0;
  for (const unsigned char* c = (const unsigned char*)s; *c; c++, n++) {
    if (n == 120) {
      fputs("...", f);
      break;
    }
    if (*c < 0x20 || *c >= 0x7f)
      fprintf(f, "\\x%02X", *c);
    else
      fputc(*c, f);
  }
}

int hz_arg_bad(const char* cmd, const char* flag, const char* what, const char* got) {
  fprintf(stderr, "hertz %s: %s expects %s, got '", cmd, flag, what);
  put_shown(stderr, got ? got : "");
  fputs("'\n", stderr);
  return 1;
}

int hz_arg_real(const char* cmd, const char* flag, const char* s, double lo, double hi,
                int open_lo, double* out) {
  double v;
  if (read_number(s, -1, &v) || !(open_lo ? v > lo : v >= lo) || !(v <= hi)) {
    char what[96];
    bound_text(what, sizeof what, lo, hi, open_lo);
    return hz_arg_bad(cmd, flag, what, s);
  }
  *out = v;
  return 0;
}

int hz_cli_number(const char* cmd, const char* flag, const char* s, double* out) {
  return hz_arg_real(cmd, flag, s, -HUGE_VAL, HUGE_VAL, 0, out);
}

static int whole(double v, long lo, long hi) {
  /* lo and hi are exactly representable (|v| <= 2^53), so the comparisons are exact */
  return v == floor(v) && v >= (double)lo && v <= (double)hi;
}

static void count_text(char* b, size_t nb, long lo, long hi) {
  if (hi >= (1L << 53))
    snprintf(b, nb, "a whole number >= %ld", lo);
  else
    snprintf(b, nb, "a whole number from %ld to %ld", lo, hi);
}

int hz_arg_count(const char* cmd, const char* flag, const char* s, long lo, long hi, long* out) {
  double v;
  if (hi > (1L << 53)) hi = 1L << 53;
  if (read_number(s, -1, &v) || !whole(v, lo, hi)) {
    char what[96];
    count_text(what, sizeof what, lo, hi);
    return hz_arg_bad(cmd, flag, what, s);
  }
  *out = (long)v;
  return 0;
}

int hz_arg_int(const char* cmd, const char* flag, const char* s, int lo, int hi, int* out) {
  long v = 0;
  if (hz_arg_count(cmd, flag, s, lo, hi, &v)) return 1;
  *out = (int)v;
  return 0;
}

/* Exactly n numbers separated by sep, each the whole of its field. */
static int read_fields(const char* s, char sep, int n, double* v) {
  if (!s) return -1;
  const char* p = s;
  for (int k = 0; k < n; k++) {
    const char* e = k < n - 1 ? strchr(p, sep) : p + strlen(p);
    if (!e || (k == n - 1 && strchr(p, sep))) return -1;
    if (read_number(p, e - p, &v[k])) return -1;
    p = e + 1;
  }
  return 0;
}

int hz_arg_band(const char* cmd, const char* flag, const char* s, const char* form, double* lo,
                double* hi) {
  double v[2];
  if (read_fields(s, ':', 2, v) || !(v[0] >= 0) || !(v[1] > v[0])) {
    /* "LO:HI" -> "LO:HI with 0 <= LO < HI (Hz)" */
    char what[96];
    const char* c = strchr(form, ':');
    int nl = c ? (int)(c - form) : 0;
    snprintf(what, sizeof what, "%s with 0 <= %.*s < %s (Hz)", form, nl, form, c ? c + 1 : "");
    return hz_arg_bad(cmd, flag, what, s);
  }
  *lo = v[0], *hi = v[1];
  return 0;
}

int hz_arg_span(const char* cmd, const char* flag, const char* s, long nmax, double* a, double* b,
                int* n) {
  double v[3];
  if (read_fields(s, ':', 3, v) || v[0] == v[1] || !whole(v[2], 2, nmax)) {
    char what[120];
    snprintf(what, sizeof what, "A:B:N with A != B and N a whole number from 2 to %ld", nmax);
    return hz_arg_bad(cmd, flag, what, s);
  }
  *a = v[0], *b = v[1], *n = (int)v[2];
  return 0;
}

int hz_arg_shard(const char* cmd, const char* flag, const char* s, long* index, long* count) {
  double v[2];
  if (read_fields(s, '/', 2, v) || !whole(v[1], 1, 1L << 30) || !whole(v[0], 0, (long)v[1] - 1))
    return hz_arg_bad(cmd, flag, "I/N with whole numbers 0 <= I < N", s);
  *index = (long)v[0], *count = (long)v[1];
  return 0;
}

int hz_arg_names(const char* cmd, const char* flag, const char* s) {
  int ok = s && *s && strlen(s) < 256, len = 0;
  for (const char* c = s; ok && *c; c++) {
    int name = (*c >= 'A' && *c <= 'Z') || (*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') ||
               *c == '_' || *c == '.';
    if (*c == ',') {
      ok = len > 0;
      len = 0;
    } else {
      ok = name;
      len++;
    }
  }
  if (!ok || len == 0)
    return hz_arg_bad(cmd, flag, "comma-separated names (letters, digits, '_', '.')", s);
  return 0;
}

int hz_arg_at(const char* cmd, const char* flag, const char* s, double* at) {
  double v;
  if (s && strcmp(s, "static") == 0) return *at = -1, 0;
  if (read_number(s, -1, &v) || !(v >= 0)) return hz_arg_bad(cmd, flag, "static or a time >= 0 (s)", s);
  *at = v;
  return 0;
}
