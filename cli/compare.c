/*
 * compare.c — `hertz compare HEALTHY FAULTY [--channel NAME] [--band LO:HI]`: RMS, crest factor,
 * kurtosis and the envelope amplitude at each characteristic frequency of two runs, side by side.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hertz_analysis.h"
#include "hertz_io.h"

typedef hz_cli_freq freq;

static int envelope_of(const char* file, const char* chan, double lo, double hi, hz_spectrum* env,
                       hz_signal_stats* st) {
  hz_error err = {0};
  double *x, fs;
  long n;
  if (hz_run_file_channel(file, chan, &x, &n, NULL, &fs, &err)) return hz_cli_fail(&err);
  hz_signal_statistics(x, n, st);
  int rc = hz_envelope_spectrum(x, n, fs, lo, hi, env);
  free(x);
  if (rc) fprintf(stderr, "hertz: error: %s: too few samples to analyse\n", file);
  return rc ? 1 : 0;
}

int hz_cmd_compare(int argc, char** argv) {
  const char* files[2] = {NULL, NULL};
  const char* chan = "sensor";
  double lo = 1500, hi = 2000;
  int nf = 0;
  for (int i = 2; i < argc; i++) {
    const char* a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      puts("usage: hertz compare HEALTHY FAULTY [--channel NAME] [--band LO:HI]\n\n"
           "A summary table: RMS, crest factor and kurtosis of both runs, and the envelope amplitude\n"
           "at each characteristic frequency of the faulty run (first three harmonics) in both, with\n"
           "their ratio.  Defaults: --channel sensor, --band 1500:2000.");
      return 0;
    }
    if (strcmp(a, "--channel") == 0 && i + 1 < argc) chan = argv[++i];
    else if (strcmp(a, "--band") == 0 && i + 1 < argc) {
      if (hz_arg_band("compare", a, argv[++i], "LO:HI", &lo, &hi)) return 1;
    } else if (a[0] != '-' && nf < 2) files[nf++] = a;
    else return hz_cli_usage_error("compare", "unknown argument '%s'", a);
  }
  if (nf != 2) return hz_cli_usage_error("compare", "needs two files (healthy, faulty)%s", "");
  hz_spectrum eh, ef;
  hz_signal_stats sh, sf;
  if (envelope_of(files[0], chan, lo, hi, &eh, &sh)) return 1;
  if (envelope_of(files[1], chan, lo, hi, &ef, &sf)) return hz_spectrum_free(&eh), 1;
  freq* fr;
  int n = hz_cli_sidecar_freqs(files[1], &fr, NULL, NULL);
  if (n < 0) return hz_spectrum_free(&eh), hz_spectrum_free(&ef), 1;
  printf("channel %s, envelope band %g-%g Hz, resolution %.3g Hz\n", chan, lo, hi, ef.df);
  printf("%-28s %14s %14s %10s\n", "", "healthy", "faulty", "ratio");
  printf("%-28s %14.5g %14.5g %10.2f\n", "RMS", sh.rms, sf.rms, sh.rms > 0 ? sf.rms / sh.rms : 0);
  printf("%-28s %14.4g %14.4g\n", "crest factor", sh.crest, sf.crest);
  printf("%-28s %14.4g %14.4g\n", "kurtosis", sh.kurtosis, sf.kurtosis);
  printf("envelope amplitude at\n");
  for (int k = 0; k < n; k++) {
    if (fr[k].hz <= 0 || strcmp(fr[k].key, "GMF") == 0 || strncmp(fr[k].key, "f_", 2) == 0) continue;
    int dup = 0;
    for (int j = 0; j < k; j++) dup |= fabs(fr[j].hz - fr[k].hz) < 1e-9 * fr[k].hz && strcmp(fr[j].key, fr[k].key) == 0;
    if (dup) continue;
    for (int h = 1; h <= 3; h++) {
      double a = hz_spectrum_peak(&eh, h * fr[k].hz, 1, NULL), b = hz_spectrum_peak(&ef, h * fr[k].hz, 1, NULL);
      char label[160];
      snprintf(label, sizeof label, "  %.80s.%.40s x%d (%.2f Hz)", fr[k].elem, fr[k].key, h, h * fr[k].hz);
      printf("%-28s %14.5g %14.5g %10.3g\n", label, a, b, a > 0 ? b / a : 0);
    }
  }
  hz_cli_freqs_free(fr, n);
  hz_spectrum_free(&eh);
  hz_spectrum_free(&ef);
  return 0;
}
