/*
 * plot.c — `hertz plot`: figures through gnuplot (a maintained plotting tool; we only write
 * its data and script).
 *
 *   hertz plot FILE [FILE2 ...] --channel NAME --out FIG.png|svg [--band LO:HI] [--fmax HZ]
 *       time waveform, amplitude spectrum and envelope spectrum (the panels of the paper's
 *       Figures 4, 5, 10), the characteristic frequencies of the first file's sidecar marked and
 *       labelled; further files are overlaid (healthy vs faulty).
 *   hertz plot FILE... --channel NAME --out FIG --trend PARAM --at ELEMENT.KEY [--harmonic N]
 *       a sweep like Figures 6-8: RMS and the envelope amplitude at a characteristic frequency
 *       against a parameter read from each run's sidecar.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>


#include "cli.h"
#include "figures.h"
#include "gnuplot.h"
#include "hertz_analysis.h"
#include "hertz_io.h"

#define MAX_FILES 16

typedef hz_cli_freq mark;

/* "element.KEY", as --at and the figure labels name a frequency */
static const char* label_of(const mark* m, char* buf, size_t n) {
  snprintf(buf, n, "%.63s.%.23s", m->elem, m->key);
  return buf;
}

static const char* base(const char* p) {
  const char* s = strrchr(p, '/');
  return s ? s + 1 : p;
}

/* a channel and its time axis (t0 + k / fs) */
static int load_channel(const char* file, const char* chan, double** t, double** x, long* n) {
  hz_error err = {0};
  double fs, t0;
  if (hz_run_file_channel(file, chan, x, n, &t0, &fs, &err)) return hz_cli_fail(&err);
  *t = malloc((size_t)*n * sizeof **t);
  for (long i = 0; i < *n; i++) (*t)[i] = t0 + (double)i / fs;
  return 0;
}

static const char* HELP =
    "usage: hertz plot FILE [FILE...] --channel NAME --out FIG.png|FIG.svg [--band LO:HI]\n"
    "                  [--fmax HZ] [--tmax S] [--marks KEY,KEY...]\n"
    "       hertz plot FILE... --channel NAME --out FIG --trend PARAM --at ELEMENT.KEY [--harmonic N]\n"
    "\n"
    "Three panels: waveform, amplitude spectrum and envelope spectrum (band-pass LO-HI Hz,\n"
    "default 1500:2000) with the first file's characteristic frequencies marked; more files are\n"
    "overlaid.  --marks keeps only the keys listed (default: BPFO,BPFI,2BSF,FTF,fr,GMF).\n"
    "With --trend: RMS and the envelope amplitude at ELEMENT.KEY (from each sidecar) against the\n"
    "parameter PARAM, one point per file, like the paper's Figures 6-8.  Needs gnuplot.\n";

/* trend rows (parameter, rms, amplitude), in the order of the parameter */
typedef struct trend_row {
  double p, rms, amp;
} trend_row;
static int by_param(const void* a, const void* b) {
  double x = ((const trend_row*)a)->p, y = ((const trend_row*)b)->p;
  return (x > y) - (x < y);
}

static int wanted(const mark* m, const char* keys) {
  const char* k = m->key;
  char list[256];
  snprintf(list, sizeof list, "%s", keys);
  for (char* tok = strtok(list, ","); tok; tok = strtok(NULL, ","))
    if (strcmp(tok, k) == 0) return 1;
  return 0;
}

int hz_cmd_plot(int argc, char** argv) {
  const char* files[MAX_FILES];
  int nf = 0;
  const char *chan = NULL, *out = NULL, *trend = NULL, *at = NULL;
  const char* keys = "BPFO,BPFI,2BSF,FTF,fr,GMF";
  double lo = 1500, hi = 2000, fmax_hz = 0, tmax = 0;
  int harmonic = 1;
  for (int i = 2; i < argc; i++) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) return fputs(HELP, stdout), 0;
    if (strcmp(a, "--channel") == 0 && v) chan = argv[++i];
    else if (strcmp(a, "--out") == 0 && v) out = argv[++i];
    else if (strcmp(a, "--trend") == 0 && v) trend = argv[++i];
    else if (strcmp(a, "--at") == 0 && v) at = argv[++i];
    else if (strcmp(a, "--marks") == 0 && v) {
      if (hz_arg_names("plot", a, v)) return 1;
      keys = argv[++i];
    } else if (strcmp(a, "--harmonic") == 0 && v) {
      if (hz_arg_int("plot", a, argv[++i], 1, 1000, &harmonic)) return 1;
    } else if (strcmp(a, "--fmax") == 0 && v) {
      if (hz_arg_real("plot", a, argv[++i], 0, HUGE_VAL, 1, &fmax_hz)) return 1;
    } else if (strcmp(a, "--tmax") == 0 && v) {
      if (hz_arg_real("plot", a, argv[++i], 0, HUGE_VAL, 1, &tmax)) return 1;
    } else if (strcmp(a, "--band") == 0 && v) {
      if (hz_arg_band("plot", a, argv[++i], "LO:HI", &lo, &hi)) return 1;
    } else if (a[0] != '-' && nf < MAX_FILES) files[nf++] = a;
    else return hz_cli_usage_error("plot", "unknown argument '%s'", a);
  }
  if (!nf || !chan || !out) return hz_cli_usage_error("plot", "needs FILE, --channel and --out%s", "");
  size_t ol = strlen(out);
  int svg = ol > 4 && strcmp(out + ol - 4, ".svg") == 0;
  if (!svg && !(ol > 4 && strcmp(out + ol - 4, ".png") == 0))
    return hz_cli_usage_error("plot", "--out must end in .png or .svg, got '%s'", out);
  if (trend && !at) return hz_cli_usage_error("plot", "--trend needs --at ELEMENT.KEY%s", "");

  char dir[64];
  if (hz_gp_tmpdir(dir, sizeof dir, "plot")) return 3;
  char script[96], path[128];
  snprintf(script, sizeof script, "%s/plot.gp", dir);
  FILE* gp = fopen(script, "w");
  int rc = gp ? 0 : 3, werr = !gp; /* werr: writing the figure's files failed */
  const char* kind = svg ? "svg" : "pngcairo";
  if (rc) {
  } else if (trend) {
    /* one point per file: parameter value, rms, envelope amplitude at the frequency; drawn in
     * the order of the parameter */
    trend_row* row = calloc((size_t)nf, sizeof *row);
    if (!row) rc = 4;
    for (int k = 0; k < nf && !rc; k++) {
      double *t = NULL, *x = NULL, pv = NAN;
      long n;
      if ((rc = load_channel(files[k], chan, &t, &x, &n))) break;
      mark* mk;
      int nm = hz_cli_sidecar_freqs(files[k], &mk, trend, &pv);
      if (nm < 0) {
        free(t), free(x);
        rc = 1;
        break;
      }
      double f0 = 0;
      char lb[96];
      for (int j = 0; j < nm; j++)
        if (strcmp(label_of(&mk[j], lb, sizeof lb), at) == 0) f0 = mk[j].hz;
      hz_cli_freqs_free(mk, nm);
      if (f0 <= 0) {
        fprintf(stderr, "hertz: error: %s: no frequency '%s' in its sidecar\n", files[k], at);
        rc = 1;
      }
      hz_signal_stats st;
      hz_signal_statistics(x, n, &st);
      hz_spectrum env;
      hz_envelope_spectrum(x, n, 1.0 / (t[1] - t[0]), lo, hi, &env);
      row[k] = (trend_row){pv, st.rms, hz_spectrum_peak(&env, harmonic * f0, 1, NULL)};
      hz_spectrum_free(&env);
      free(t);
      free(x);
    }
    snprintf(path, sizeof path, "%s/trend.dat", dir);
    FILE* d = rc ? NULL : fopen(path, "w");
    if (d) {
      qsort(row, (size_t)nf, sizeof *row, by_param);
      for (int k = 0; k < nf; k++) fprintf(d, "%.10g %.10g %.10g\n", row[k].p, row[k].rms, row[k].amp);
      hz_fig_trend s = {.terminal = kind, .out = out, .data = path, .channel = chan, .at = at,
                        .param = trend, .harmonic = harmonic};
      if (fclose(d) | hz_fig_trend_script(gp, &s)) rc = 3, werr = 1;
    } else if (!rc) {
      rc = 3, werr = 1;
    }
    free(row);
  } else {
    mark* mk;
    int nm = hz_cli_sidecar_freqs(files[0], &mk, NULL, NULL);
    if (nm < 0) rc = 1;
    const char* label[MAX_FILES];
    for (int k = 0; k < nf && !rc; k++) {
      double *t = NULL, *x = NULL;
      long n;
      label[k] = base(files[k]);
      if ((rc = load_channel(files[k], chan, &t, &x, &n))) break;
      double fs = 1.0 / (t[1] - t[0]);
      hz_spectrum sp, env;
      hz_amplitude_spectrum(x, n, fs, &sp);
      hz_envelope_spectrum(x, n, fs, lo, hi, &env);
      const char* what[3] = {"wave", "spec", "env"};
      for (int w = 0; w < 3 && !rc; w++) {
        FILE* d = hz_fig_signal_data(path, sizeof path, dir, what[w], k) ? NULL : fopen(path, "w");
        if (!d) {
          rc = 3, werr = 1;
          break;
        }
        if (w == 0) {
          for (long i = 0; i < n && (!tmax || t[i] - t[0] <= tmax); i++) fprintf(d, "%.9g %.9g\n", t[i], x[i]);
        } else {
          const hz_spectrum* sv = w == 1 ? &sp : &env;
          for (int i = 1; i < sv->nbin; i++) fprintf(d, "%.9g %.9g\n", i * sv->df, sv->amp[i]);
        }
        if (fclose(d)) rc = 3, werr = 1;
      }
      hz_spectrum_free(&sp);
      hz_spectrum_free(&env);
      free(t);
      free(x);
    }
    hz_fig_mark* marks = nm > 0 ? calloc((size_t)nm, sizeof *marks) : NULL;
    int nmark = 0;
    if (!rc && nm > 0 && !marks) rc = 4;
    if (!rc) {
      double emax = fmax_hz > 0 ? fmax_hz : 0;
      if (emax <= 0)
        for (int j = 0; j < nm; j++)
          if (wanted(&mk[j], keys) && strcmp(mk[j].key, "GMF") != 0) emax = fmax(emax, 3.2 * mk[j].hz);
      if (emax <= 0) emax = 500;
      /* mark the faulty elements' frequencies (and the mesh's); all when nothing is faulty;
       * a frequency already marked is not marked again */
      int any_faulty = 0;
      for (int j = 0; j < nm; j++) any_faulty |= mk[j].faulty;
      for (int j = 0; j < nm && !rc; j++) {
        if (!wanted(&mk[j], keys) || mk[j].hz <= 0 || mk[j].hz > emax) continue;
        if (any_faulty && !mk[j].faulty && strcmp(mk[j].key, "GMF") != 0) continue;
        int dup = 0;
        for (int q = 0; q < j; q++)
          dup |= fabs(mk[q].hz - mk[j].hz) < 1e-6 * mk[j].hz && wanted(&mk[q], keys) &&
                 (!any_faulty || mk[q].faulty);
        if (dup) continue;
        char lb[96];
        char* text = hz_cli_printf("%s %.1f", label_of(&mk[j], lb, sizeof lb), mk[j].hz);
        if (!text) rc = 4;
        marks[nmark++] = (hz_fig_mark){text, mk[j].hz};
      }
      hz_fig_signal s = {.terminal = kind, .out = out, .dir = dir, .channel = chan, .nfile = nf,
                         .file_label = label, .mark = marks, .nmark = nmark, .emax = emax,
                         .lo = lo, .hi = hi};
      if (!rc && hz_fig_signal_script(gp, &s)) rc = 3, werr = 1;
    }
    for (int j = 0; j < nmark; j++) free((char*)marks[j].text);
    free(marks);
    hz_cli_freqs_free(mk, nm);
  }
  if (gp && fclose(gp) && !rc) rc = 3, werr = 1;
  if (werr) fprintf(stderr, "hertz: error: cannot write the figure's data or script in %s\n", dir);
  if (!rc && hz_cli_gnuplot("plot", script)) {
    fprintf(stderr, "hertz: error: gnuplot failed (is it installed? scripts/setup.sh installs gnuplot-nox)\n");
    rc = 3;
  }
  hz_gp_rmdir(dir);
  if (!rc) printf("wrote %s\n", out);
  return rc;
}
