/*
 * gp_check.h — a strict reader of the gnuplot scripts hertz writes (cli/figures.c), for
 * tests/test_gnuplot.c and tests/fuzz/fuzz_plot.c.  It accepts a script only if
 *  - every line starts with `set`, `unset` or `plot`, and outside string literals holds only
 *    words of the writers' own vocabulary, numbers and , . : [ ] ( ) - + * / = : no backquote,
 *    no @ or $, no ';' (a second command), no '#', no backslash (no continued line), no
 *    `system`, `load`, `call`, `print`, ...;
 *  - a single-quoted literal (the writers' constants) holds printable ASCII without quote,
 *    backslash, backquote, @ or $;
 *  - a double-quoted literal (hz_gp_str) holds no raw backquote, @, $ or control byte, and every
 *    backslash starts a three-digit octal escape of a byte 1..255;
 *  - every double-quoted text is drawn `noenhanced`, and every file name (after `set output`,
 *    and each data file of a `plot`) is absolute or starts with "./".
 * The decoded literals are kept, so that a test can find the text it put in.
 */
#ifndef HZ_GP_CHECK_H
#define HZ_GP_CHECK_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct gp_lit {
  char* text; /* decoded, NUL-terminated (a literal holds no NUL) */
  size_t len;
  int file; /* a file name (set output, plot) */
} gp_lit;

typedef struct gp_scan {
  gp_lit* lit;
  int nlit, cap;
  char err[320];
} gp_scan;

static void gp_scan_free(gp_scan* s) {
  for (int i = 0; i < s->nlit; i++) free(s->lit[i].text);
  free(s->lit);
  memset(s, 0, sizeof *s);
}

static const char* const GP_WORDS[] = {
    "set", "unset", "plot", "terminal", "pngcairo", "svg", "size", "font", "termoption",
    "noenhanced", "enhanced", "output", "multiplot", "layout", "title", "notitle", "lmargin",
    "rmargin", "at", "screen", "grid", "key", "top", "left", "right", "outside", "logscale", "x",
    "y", "format", "xrange", "yrange", "xlabel", "ylabel", "arrow", "from", "graph", "to", "nohead",
    "dt", "lc", "rgb", "using", "with", "lines", "linespoints", "points", "lw", "pt", "ps", "pi",
    "ytics", "datafile", "missing", "object", "rect", "first", "behind", "fc", "fillstyle", "solid",
    "noborder", "label", "offset", "rotate", "by", "tc", NULL};

static int gp_word_ok(const char* w, size_t n) {
  for (int i = 0; GP_WORDS[i]; i++)
    if (strlen(GP_WORDS[i]) == n && memcmp(GP_WORDS[i], w, n) == 0) return 1;
  return 0;
}

static int gp_fail(gp_scan* s, int line, const char* what, const char* at, size_t n) {
  snprintf(s->err, sizeof s->err, "line %d: %s at '%.*s'", line, what, (int)(n < 40 ? n : 40), at);
  return -1;
}

static int gp_push(gp_scan* s, char* text, size_t len, int file) {
  if (s->nlit == s->cap) {
    int cap = s->cap ? 2 * s->cap : 32;
    gp_lit* l = realloc(s->lit, (size_t)cap * sizeof *l);
    if (!l) return free(text), -1;
    s->lit = l, s->cap = cap;
  }
  s->lit[s->nlit++] = (gp_lit){text, len, file};
  return 0;
}

static int gp_isword(int c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
static int gp_isdigit(int c) { return c >= '0' && c <= '9'; }

/* 0 if the script passes; -1 with s->err saying where it does not */
static int gp_check(const char* script, size_t n, gp_scan* s) {
  memset(s, 0, sizeof *s);
  const unsigned char* p = (const unsigned char*)script;
  size_t i = 0;
  int line = 0;
  while (i < n) {
    size_t end = i;
    while (end < n && p[end] != '\n') end++;
    if (end == n) return gp_fail(s, line + 1, "script does not end with a newline", script + i, n - i);
    line++;
    /* tokens of the line */
    const char* first = NULL;
    size_t firstn = 0;
    int ntok = 0, is_plot = 0, want_file = 0, prev_output = 0, need_noenh = 0;
    size_t j = i;
    while (j < end) {
      unsigned c = p[j];
      if (c == ' ') {
        j++;
        continue;
      }
      if (need_noenh && !(gp_isword((int)c))) return gp_fail(s, line, "text literal without noenhanced", script + j, end - j);
      if (gp_isword((int)c)) {
        size_t k = j;
        while (k < end && (gp_isword(p[k]) || gp_isdigit(p[k]))) k++;
        if (!gp_word_ok(script + j, k - j)) return gp_fail(s, line, "word outside the writers' vocabulary", script + j, k - j);
        if (need_noenh && !(k - j == 10 && memcmp(script + j, "noenhanced", 10) == 0))
          return gp_fail(s, line, "text literal without noenhanced", script + j, k - j);
        need_noenh = 0;
        if (!ntok) first = script + j, firstn = k - j;
        if (!ntok && firstn == 4 && memcmp(first, "plot", 4) == 0) is_plot = 1, want_file = 1;
        else want_file = 0;
        prev_output = ntok == 1 && k - j == 6 && memcmp(script + j, "output", 6) == 0 && firstn == 3 &&
                      memcmp(first, "set", 3) == 0;
        ntok++;
        j = k;
        continue;
      }
      if (!ntok) return gp_fail(s, line, "a line must start with set, unset or plot", script + j, end - j);
      if (gp_isdigit((int)c) || c == '.') {
        size_t k = j;
        while (k < end && (gp_isdigit(p[k]) || p[k] == '.' || p[k] == 'e' ||
                           ((p[k] == '-' || p[k] == '+') && (p[k - 1] == 'e'))))
          k++;
        j = k, ntok++, want_file = 0, prev_output = 0;
        continue;
      }
      if (c == '\'' || c == '"') {
        int file = (is_plot && want_file) || prev_output;
        size_t k = j + 1, close = j + 1;
        while (close < end && p[close] != c) close++;
        char* text = malloc(close - j + 1);
        size_t len = 0;
        if (!text) return -1;
        for (;; k++) {
          if (k >= end) return free(text), gp_fail(s, line, "literal not closed on its line", script + j, end - j);
          unsigned d = p[k];
          if (d == c) break;
          if (d < 0x20 || d == 0x7f || d == '`' || d == '@' || d == '$')
            return free(text), gp_fail(s, line, "raw special byte in a literal", script + k, end - k);
          if (c == '\'') {
            if (d == '\\' || d >= 0x80) return free(text), gp_fail(s, line, "backslash or non-ASCII in a constant", script + k, end - k);
            text[len++] = (char)d;
          } else if (d == '\\') {
            if (k + 3 >= end || p[k + 1] < '0' || p[k + 1] > '3' || p[k + 2] < '0' || p[k + 2] > '7' ||
                p[k + 3] < '0' || p[k + 3] > '7')
              return free(text), gp_fail(s, line, "backslash without a three-digit octal escape", script + k, end - k);
            unsigned v = (p[k + 1] - '0') * 64u + (p[k + 2] - '0') * 8u + (p[k + 3] - '0');
            if (!v) return free(text), gp_fail(s, line, "octal escape of NUL", script + k, end - k);
            text[len++] = (char)v;
            k += 3;
          } else {
            text[len++] = (char)d;
          }
        }
        text[len] = 0;
        if (file && !(text[0] == '/' || (text[0] == '.' && text[1] == '/')))
          return free(text), gp_fail(s, line, "file name neither absolute nor ./", script + j, end - j);
        if (c == '"' && !file) need_noenh = 1;
        if (gp_push(s, text, len, file)) return -1;
        j = k + 1, ntok++, want_file = 0, prev_output = 0;
        continue;
      }
      if (strchr(",:[]()-+*/=", (int)c) && c) {
        want_file = is_plot && c == ',';
        prev_output = 0;
        j++, ntok++;
        continue;
      }
      return gp_fail(s, line, "character outside literals not in the writers' set", script + j, end - j);
    }
    if (need_noenh) return gp_fail(s, line, "text literal without noenhanced at the end of the line", script + i, end - i);
    if (!ntok) return gp_fail(s, line, "empty line", script + i, 1);
    i = end + 1;
  }
  return 0;
}

/* the first literal whose decoded text contains `want` (file names included), or NULL */
static const gp_lit* gp_find(const gp_scan* s, const char* want, int file) {
  for (int i = 0; i < s->nlit; i++)
    if ((file < 0 || s->lit[i].file == file) && strstr(s->lit[i].text, want)) return &s->lit[i];
  return NULL;
}

#endif
