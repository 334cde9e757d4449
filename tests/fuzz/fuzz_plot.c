/*
 * The figures' gnuplot scripts (cli/figures.c through cli/gnuplot.c) from random names: the
 * input is up to 12 NUL-separated fields (model, DOFs, units, paths, parameter, line, channel,
 * file and mark names) after one byte of counts.  Each of the four writers (frf, campbell, plot,
 * plot --trend) must produce a script that the strict reader of tests/gp_check.h accepts (no
 * command but set/unset/plot, no backquote, @, $, ';' or unknown word outside a literal, every
 * literal closed on its line, every file name absolute or ./, every text noenhanced), and that
 * holds each name, decoded, in one of its literals.  gnuplot itself is not run.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figures.h"
#include "gnuplot.h"
#include "gp_check.h"

#define NFIELD 12

static void fail(const char* what, const char* why, const char* script) {
  fprintf(stderr, "fuzz_plot: %s: %s\n--- script ---\n%s\n", what, why, script);
  abort();
}

/* the script passes the reader and holds every name of `want` */
static void check(const char* what, char* buf, size_t n, const char* const* want, int nwant) {
  gp_scan sc;
  if (gp_check(buf, n, &sc)) fail(what, sc.err, buf);
  for (int i = 0; i < nwant; i++)
    if (!gp_find(&sc, want[i], -1)) fail(what, "a name is missing from the literals", buf);
  gp_scan_free(&sc);
}

/* the output file: the literal after `set output` is the name, or ./name */
static void check_output(const char* what, char* buf, size_t n, const char* out) {
  gp_scan sc;
  if (gp_check(buf, n, &sc)) fail(what, sc.err, buf);
  int ok = 0;
  for (int i = 0; i < sc.nlit && !ok; i++)
    if (sc.lit[i].file)
      ok = strcmp(sc.lit[i].text, out) == 0 ||
           (strncmp(sc.lit[i].text, "./", 2) == 0 && strcmp(sc.lit[i].text + 2, out) == 0);
  if (!ok) fail(what, "the output file is not in the script as given", buf);
  gp_scan_free(&sc);
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || size > 8192) return 0;
  unsigned flags = data[0];
  /* the fields, NUL-terminated copies */
  char* copy = malloc(size + 1);
  if (!copy) return 0;
  memcpy(copy, data + 1, size - 1);
  copy[size - 1] = 0;
  const char* f[NFIELD];
  size_t at = 0;
  for (int i = 0; i < NFIELD; i++) {
    f[i] = at < size - 1 ? copy + at : "";
    if (at < size - 1) at += strlen(copy + at) + 1;
  }
  const char* term = flags & 1 ? "svg" : "pngcairo";
  int nmode = (int)((flags >> 1) & 3), nline = (int)((flags >> 3) & 7) * 3;
  int nfile = 1 + (int)((flags >> 6) & 1), nmark = (int)((flags >> 7) & 1) * 2;
  char* buf = NULL;
  size_t n = 0;
  FILE* m;

  /* frf */
  double modes[3] = {12.5, 140, 2200};
  m = open_memstream(&buf, &n);
  if (!m) abort();
  hz_fig_frf fr = {.terminal = term, .out = f[4], .data = f[5], .model = f[0], .input = f[1],
                   .output = f[2], .unit = f[3], .per = f[6], .lo = 1, .hi = 1e4,
                   .log_freq = (int)(flags & 2), .modes = modes, .nmode = nmode};
  if (hz_fig_frf_script(m, &fr)) abort();
  fclose(m);
  const char* wf[] = {f[0], f[1], f[2], f[3], f[6]};
  check("frf", buf, n, wf, 5);
  check_output("frf", buf, n, f[4]);
  free(buf);

  /* campbell */
  const char* lines[21];
  for (int l = 0; l < nline; l++) lines[l] = f[7 + l % 5];
  m = open_memstream(&buf, &n);
  if (!m) abort();
  hz_fig_campbell ca = {.terminal = term, .out = f[4], .data = f[5], .crossings = f[8],
                        .title = f[0], .param = f[9], .unit = f[10], .xmin = 1, .xmax = 0,
                        .top = 900, .npoint = 1 + (int)flags, .nmode = nmode, .nline = nline,
                        .ncross = (int)(flags & 4), .line_name = lines, .band_lo = 600,
                        .band_hi = (flags & 8) ? 800 : 0};
  if (hz_fig_campbell_script(m, &ca)) abort();
  fclose(m);
  const char* wc[] = {f[0], f[9], f[10]};
  check("campbell", buf, n, wc, f[10][0] ? 3 : 2);
  check("campbell lines", buf, n, lines, nline < 5 ? nline : 5); /* 5 distinct names */
  check_output("campbell", buf, n, f[4]);
  free(buf);

  /* plot: waveform, spectrum, envelope */
  const char* labels[2] = {f[7], f[8]};
  hz_fig_mark marks[2] = {{f[9], 10}, {f[11], 87.5}};
  m = open_memstream(&buf, &n);
  if (!m) abort();
  hz_fig_signal sg = {.terminal = term, .out = f[4], .dir = f[5], .channel = f[6],
                      .nfile = nfile, .file_label = labels, .mark = marks, .nmark = nmark,
                      .emax = 500, .lo = 1500, .hi = 2000};
  /* a folder name too long for a data file's path is refused, not cut */
  int rc = hz_fig_signal_script(m, &sg);
  fclose(m);
  if (rc == 0) {
    const char* ws[5] = {f[6]};
    int nw = 1;
    for (int k = 0; k < nfile; k++) ws[nw++] = labels[k];
    for (int k = 0; k < nmark; k++) ws[nw++] = marks[k].text;
    check("plot", buf, n, ws, nw);
    check_output("plot", buf, n, f[4]);
  } else if (strlen(f[5]) < 4000) {
    fail("plot", "the writer refused a script it can write", buf ? buf : "");
  }
  free(buf);

  /* plot --trend */
  m = open_memstream(&buf, &n);
  if (!m) abort();
  hz_fig_trend tr = {.terminal = term, .out = f[4], .data = f[5], .channel = f[6], .at = f[9],
                     .param = f[10], .harmonic = (int)flags};
  if (hz_fig_trend_script(m, &tr)) abort();
  fclose(m);
  const char* wt[] = {f[6], f[9], f[10]};
  check("trend", buf, n, wt, 3);
  check_output("trend", buf, n, f[4]);
  free(buf);

  free(copy);
  return 0;
}
