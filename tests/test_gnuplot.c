/*
 * test_gnuplot.c — the figures' gnuplot path (cli/gnuplot.c, cli/figures.c):
 *  - the string escaper over every byte 1..255 (alone, between letters, all in one string): one
 *    line, accepted by the strict script reader (tests/gp_check.h), decoded to the same bytes;
 *    then read back by gnuplot itself (`print` into a file) when gnuplot is installed;
 *  - file names: a relative name gets "./", so '<cmd', '|cmd', '-', '+', '' and '~' stay names;
 *  - the launcher: a script path holding quotes, spaces, $(...) and backquotes runs as one
 *    argument, and nothing of it is executed;
 *  - each figure writer with hostile names (quotes, newlines, backquotes, system, $(...),
 *    enhanced-text markup): the script passes the reader and holds every name as text;
 *  - the figures' measurable look: the FRF panels' margins are one pair of fixed numbers, set
 *    before the first panel; the Campbell line styles are pairwise distinct.
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "figures.h"
#include "gnuplot.h"
#include "gp_check.h"
#include "test_util.h"

/* what f wrote into a memory stream, NUL-terminated; *n its length */
typedef struct mem {
  char* buf;
  size_t n;
  FILE* f;
} mem;
static void mem_open(mem* m) {
  m->buf = NULL, m->n = 0;
  m->f = open_memstream(&m->buf, &m->n);
  if (!m->f) abort();
}
static void mem_close(mem* m) { fclose(m->f); }

/* hz_gp_str(s) inside "set title ... noenhanced": one line, accepted, decoded back to s */
static int literal_round_trip(const char* s) {
  mem m;
  mem_open(&m);
  fputs("set title ", m.f);
  hz_gp_str(m.f, s);
  fputs(" noenhanced\n", m.f);
  mem_close(&m);
  int nl = 0;
  for (size_t i = 0; i < m.n; i++) nl += m.buf[i] == '\n';
  gp_scan sc;
  int ok = nl == 1 && gp_check(m.buf, m.n, &sc) == 0 && sc.nlit == 1 && strcmp(sc.lit[0].text, s) == 0;
  if (!ok) fprintf(stderr, "  literal of %d bytes (first 0x%02x): %s: %s\n", (int)strlen(s),
                   (unsigned char)s[0], m.buf, sc.err);
  gp_scan_free(&sc);
  free(m.buf);
  return ok;
}

static int gnuplot_installed(void) {
  const char* path = getenv("PATH");
  if (!path) return 0;
  char* copy = strdup(path);
  int found = 0;
  for (char* d = strtok(copy, ":"); d && !found; d = strtok(NULL, ":")) {
    char p[4096];
    snprintf(p, sizeof p, "%s/gnuplot", d);
    found = access(p, X_OK) == 0;
  }
  free(copy);
  return found;
}

static char* read_file(const char* path, size_t* n) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  char* buf = NULL;
  size_t cap = 0;
  *n = 0;
  for (;;) {
    if (*n + 4096 > cap) buf = realloc(buf, cap = 2 * cap + 4096);
    size_t r = fread(buf + *n, 1, 4096, f);
    *n += r;
    if (!r) break;
  }
  fclose(f);
  buf[*n] = 0;
  return buf;
}

static int count_files(const char* dir) {
  DIR* d = opendir(dir);
  int n = 0;
  for (struct dirent* e; d && (e = readdir(d));) n += e->d_name[0] != '.';
  if (d) closedir(d);
  return n;
}

/* the hostile names every writer gets */
static const char* const HOSTILE[] = {
    "x'\nsystem 'touch PWNED_a'\nset title 'y",
    "a\"; system(\"touch PWNED_b\"); \"",
    "`touch PWNED_c`",
    "$(touch PWNED_d)",
    "@mac x_1^2 {b} &{c} ~a",
    "back\\slash\\\nline\r\t\x7f\xff\xfe end",
    "<touch PWNED_e",
    "|touch PWNED_f",
    "",
};
#define NHOSTILE ((int)(sizeof HOSTILE / sizeof *HOSTILE))

/* a script passes the reader and holds each of `want` (n of them) as text or file name */
static void check_script(const char* what, mem* m, const char* const* want, int n) {
  gp_scan sc;
  int rc = gp_check(m->buf, m->n, &sc);
  CHECK(rc == 0, "%s: the script fails the reader: %s\n%s", what, sc.err, m->buf);
  int found = 0;
  for (int i = 0; i < n && rc == 0; i++) {
    const gp_lit* l = gp_find(&sc, want[i], -1);
    CHECK(l, "%s: '%s' is not in any literal", what, want[i]);
    found += l != NULL;
  }
  if (rc == 0 && found == n) printf("  ok  %-52s %d literals\n", what, sc.nlit);
  gp_scan_free(&sc);
}

int main(void) {
  /* every byte alone, between letters, doubled, and all of them in one string */
  int good = 0;
  char s[1024];
  for (int c = 1; c < 256; c++) {
    s[0] = (char)c, s[1] = 0;
    good += literal_round_trip(s);
    snprintf(s, sizeof s, "a%cb%c%cc", c, c, c);
    good += literal_round_trip(s);
  }
  CHECK(good == 2 * 255, "escaper: %d of %d literals read back", good, 2 * 255);
  for (int c = 1; c < 256; c++) s[c - 1] = (char)c;
  s[255] = 0;
  CHECK(literal_round_trip(s), "escaper: the 255 bytes in one string");
  if (good == 2 * 255) printf("  ok  %-52s %d\n", "escaper: literals decoded to their bytes", good + 1);

  /* file names */
  static const char* const names[][2] = {{"<touch x", "./<touch x"}, {"|cmd", "./|cmd"},
                                         {"-", "./-"},               {"+", "./+"},
                                         {"++", "./++"},             {"", "./"},
                                         {"~/a.png", "./~/a.png"},   {"/tmp/a b.png", "/tmp/a b.png"},
                                         {"f'ig\n.png", "./f'ig\n.png"}};
  for (size_t k = 0; k < sizeof names / sizeof *names; k++) {
    mem m;
    mem_open(&m);
    fputs("set output ", m.f);
    hz_gp_path(m.f, names[k][0]);
    fputc('\n', m.f);
    mem_close(&m);
    gp_scan sc;
    int rc = gp_check(m.buf, m.n, &sc);
    CHECK(rc == 0 && sc.nlit == 1 && strcmp(sc.lit[0].text, names[k][1]) == 0,
          "path '%s' -> %s (%s)", names[k][0], m.buf, sc.err);
    gp_scan_free(&sc);
    free(m.buf);
  }

  /* gnuplot reads the literals back: `print` of each into a file */
  char dir[64];
  CHECK(hz_gp_tmpdir(dir, sizeof dir, "test") == 0, "a temporary folder");
  if (!gnuplot_installed()) {
    printf("  skip gnuplot round trip: gnuplot is not installed (scripts/setup.sh installs it)\n");
  } else {
    /* the script's folder name holds what a shell would run: the launcher passes it as one
     * argument, so nothing is created and the script still runs */
    char sub[256], script[512], out[512];
    snprintf(sub, sizeof sub, "%s/a'b \" $(touch PWNED_g) `touch PWNED_h`;touch PWNED_i", dir);
    CHECK(mkdir(sub, 0700) == 0, "mkdir %s", sub);
    snprintf(script, sizeof script, "%s/print.gp", sub);
    snprintf(out, sizeof out, "%s/printed.txt", sub);
    FILE* gp = fopen(script, "w");
    fputs("set print ", gp);
    hz_gp_path(gp, out);
    fputc('\n', gp);
    mem want;
    mem_open(&want);
    for (int c = 1; c < 256; c++) {
      snprintf(s, sizeof s, "<%c>", c);
      fputs("print ", gp);
      hz_gp_str(gp, s);
      fputc('\n', gp);
      fprintf(want.f, "%s\n", s);
    }
    for (int i = 0; i < NHOSTILE; i++) {
      fputs("print ", gp);
      hz_gp_str(gp, HOSTILE[i]);
      fputc('\n', gp);
      fprintf(want.f, "%s\n", HOSTILE[i]);
    }
    fclose(gp);
    mem_close(&want);
    char cwd[4096];
    CHECK(getcwd(cwd, sizeof cwd) != NULL, "getcwd");
    CHECK(chdir(dir) == 0, "chdir %s", dir); /* any PWNED_* would land here */
    int rc = hz_cli_gnuplot("test", script);
    CHECK(rc == 0, "gnuplot ran the script under a hostile folder name");
    size_t n = 0;
    char* got = read_file(out, &n);
    CHECK(got && n == want.n && memcmp(got, want.buf, n) == 0,
          "gnuplot printed %zu bytes, want %zu: the literals do not read back", n, want.n);
    if (got && n == want.n && memcmp(got, want.buf, n) == 0)
      printf("  ok  %-52s %zu bytes\n", "gnuplot prints back bytes 1..255 and hostile names", n);
    free(got);
    free(want.buf);
    unlink(out);
    unlink(script);
    rmdir(sub);
    CHECK(count_files(dir) == 0, "the launcher or gnuplot created %d file(s) in %s",
          count_files(dir), dir);
    CHECK(chdir(cwd) == 0, "chdir back");
  }

  /* the writers with hostile names */
  for (int i = 0; i < NHOSTILE; i++) {
    const char* h = HOSTILE[i];
    double modes[3] = {10, 100, 1000};
    mem m;
    mem_open(&m);
    hz_fig_frf fr = {.terminal = "pngcairo", .out = h, .data = "/tmp/d.dat", .model = h,
                     .input = h, .output = h, .unit = h, .per = h, .lo = 1, .hi = 1e4,
                     .log_freq = 1, .modes = modes, .nmode = 3};
    CHECK(hz_fig_frf_script(m.f, &fr) == 0, "frf writer");
    mem_close(&m);
    const char* want[] = {h};
    check_script("frf script, hostile names", &m, want, 1);
    free(m.buf);

    const char* lines[3] = {h, "mesh.GMFx1", h};
    mem_open(&m);
    hz_fig_campbell ca = {.terminal = "svg", .out = h, .data = h, .crossings = h, .title = h,
                          .param = h, .unit = h, .xmin = 0, .xmax = 1, .top = 100, .npoint = 5,
                          .nmode = 2, .nline = 3, .ncross = 1, .line_name = lines, .band_lo = 1,
                          .band_hi = 2};
    CHECK(hz_fig_campbell_script(m.f, &ca) == 0, "campbell writer");
    mem_close(&m);
    check_script("campbell script, hostile names", &m, want, 1);
    free(m.buf);

    const char* labels[2] = {h, h};
    hz_fig_mark marks[2] = {{h, 10}, {"b.BPFO 87.5", 87.5}};
    mem_open(&m);
    hz_fig_signal sg = {.terminal = "pngcairo", .out = h, .dir = h, .channel = h, .nfile = 2,
                        .file_label = labels, .mark = marks, .nmark = 2, .emax = 500, .lo = 1,
                        .hi = 2};
    CHECK(hz_fig_signal_script(m.f, &sg) == 0, "signal writer");
    mem_close(&m);
    check_script("plot script, hostile names", &m, want, 1);
    free(m.buf);

    mem_open(&m);
    hz_fig_trend tr = {.terminal = "svg", .out = h, .data = h, .channel = h, .at = h, .param = h,
                       .harmonic = 2};
    CHECK(hz_fig_trend_script(m.f, &tr) == 0, "trend writer");
    mem_close(&m);
    check_script("plot --trend script, hostile names", &m, want, 1);
    free(m.buf);
  }
  /* a writer refuses what would not make a script: an unknown terminal, a log axis from 0 */
  {
    mem m;
    mem_open(&m);
    hz_fig_frf fr = {.terminal = "pngcairo\nsystem 'x'", .out = "a.png", .data = "/d",
                     .model = "m", .input = "a", .output = "b", .unit = "u", .per = "N",
                     .lo = 1, .hi = 2};
    CHECK(hz_fig_frf_script(m.f, &fr) == -1, "frf writer takes an unknown terminal");
    fr.terminal = "svg", fr.lo = 0, fr.log_freq = 1;
    CHECK(hz_fig_frf_script(m.f, &fr) == -1, "frf writer draws a log axis from 0 Hz");
    mem_close(&m);
    free(m.buf);
  }

  /* FRF: one pair of fixed margins, before the first panel, for both; the log axis */
  {
    mem m;
    mem_open(&m);
    hz_fig_frf fr = {.terminal = "pngcairo", .out = "f.png", .data = "/d", .model = "m",
                     .input = "a", .output = "b", .unit = "m/s^2", .per = "N", .lo = 1,
                     .hi = 1e4, .log_freq = 1};
    hz_fig_frf_script(m.f, &fr);
    mem_close(&m);
    const char* first_plot = strstr(m.buf, "\nplot ");
    const char* lm = strstr(m.buf, "set lmargin at screen 0.10\n");
    const char* rm = strstr(m.buf, "set rmargin at screen 0.96\n");
    int nmargin = 0;
    for (const char* q = m.buf; (q = strstr(q, "margin")); q++) nmargin++;
    CHECK(lm && rm && first_plot && lm < first_plot && rm < first_plot && nmargin == 2,
          "frf: margins once, fixed, before the first panel:\n%s", m.buf);
    CHECK(strstr(m.buf, "set logscale x\n") != NULL, "frf: log frequency axis by default");
    if (lm && rm && nmargin == 2) printf("  ok  %-52s l %.2f r %.2f\n", "frf: both panels' frame", HZ_FIG_FRF_LMARGIN, HZ_FIG_FRF_RMARGIN);
    free(m.buf);
    mem_open(&m);
    fr.log_freq = 0, fr.lo = 0;
    hz_fig_frf_script(m.f, &fr);
    mem_close(&m);
    CHECK(strstr(m.buf, "logscale x") == NULL, "frf: linear frequency axis when asked");
    free(m.buf);
  }

  /* Campbell: every pair of the styles differs */
  int same = 0;
  for (int a = 0; a < HZ_FIG_CAMPBELL_STYLES; a++)
    for (int b = 0; b < a; b++) {
      const char *ca, *cb;
      int da, db, pa, pb;
      hz_fig_campbell_style(a, &ca, &da, &pa);
      hz_fig_campbell_style(b, &cb, &db, &pb);
      if (strcmp(ca, cb) == 0 && da == db && pa == pb) {
        if (!same) fprintf(stderr, "  lines %d and %d: %s dt %d pt %d\n", b, a, ca, da, pa);
        same++;
      }
    }
  CHECK(same == 0, "campbell: %d pairs of lines share colour, dash and point", same);
  if (!same) printf("  ok  %-52s %d\n", "campbell: distinct line styles", HZ_FIG_CAMPBELL_STYLES);
  /* the first eight differ in colour, as a reader sees first */
  int colours = 0;
  for (int a = 0; a < 8; a++)
    for (int b = 0; b < a; b++) {
      const char *ca, *cb;
      int d, p;
      hz_fig_campbell_style(a, &ca, &d, &p);
      hz_fig_campbell_style(b, &cb, &d, &p);
      colours += strcmp(ca, cb) == 0;
    }
  CHECK(colours == 0, "campbell: the first 8 lines share a colour %d times", colours);
  rmdir(dir);
  return hzt_finish();
}
