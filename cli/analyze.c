/*
 * analyze.c — `hertz analyze FILE --channel NAME [--band LO:HI] [--json]`.
 *
 * Reads a run's data (CSV or NPY) and its sidecar, and reports: RMS, peak, crest factor and
 * kurtosis; the strongest lines of the amplitude and envelope spectra; the envelope amplitude at
 * every characteristic frequency in the sidecar (and its harmonics), each also as a ratio to the
 * envelope spectrum's median; and the sidebands around each GMF harmonic.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "cli.h"
#include "hertz_analysis.h"
#include "hertz_io.h"

typedef hz_cli_freq freq;

typedef struct line {
  double f, a;
} line;

/* the k strongest local maxima of a spectrum above fmin */
static int top_lines(const hz_spectrum* s, double fmin, line* out, int k) {
  int n = 0;
  for (int i = 2; i + 1 < s->nbin; i++) {
    double a = s->amp[i];
    if (i * s->df < fmin || a <= s->amp[i - 1] || a < s->amp[i + 1]) continue;
    int pos = n < k ? n++ : k;
    if (pos == k && a <= out[k - 1].a) continue;
    if (pos == k) pos = k - 1;
    while (pos > 0 && out[pos - 1].a < a) {
      out[pos] = out[pos - 1];
      pos--;
    }
    out[pos].f = i * s->df;
    out[pos].a = a;
  }
  return n;
}

static const char* HELP =
    "usage: hertz analyze FILE.csv|FILE.npy --channel NAME [--band LO:HI] [--harmonics N] [--json]\n"
    "\n"
    "Statistics (RMS, peak, crest factor, kurtosis), the strongest spectrum and envelope lines,\n"
    "the envelope amplitude at each characteristic frequency of the run (from FILE.yaml) and its\n"
    "harmonics with their ratio to the envelope spectrum's median, and the sidebands around each\n"
    "GMF harmonic.  --band is the envelope's band-pass in Hz (default 1500:2000, the paper's).\n";

int hz_cmd_analyze(int argc, char** argv) {
  const char* file = NULL;
  const char* chan = NULL;
  double lo = 1500, hi = 2000;
  int json = 0, nharm = 3;
  for (int i = 2; i < argc; i++) {
    const char* a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) return fputs(HELP, stdout), 0;
    if (strcmp(a, "--channel") == 0 && i + 1 < argc) chan = argv[++i];
    else if (strcmp(a, "--band") == 0 && i + 1 < argc) {
      if (hz_arg_band("analyze", a, argv[++i], "LO:HI", &lo, &hi)) return 1;
    } else if (strcmp(a, "--harmonics") == 0 && i + 1 < argc) {
      if (hz_arg_int("analyze", a, argv[++i], 1, 1000, &nharm)) return 1;
    }
    else if (strcmp(a, "--json") == 0) json = 1;
    else if (a[0] != '-' && !file) file = a;
    else return hz_cli_usage_error("analyze", "unknown argument '%s'", a);
  }
  if (!file || !chan) return hz_cli_usage_error("analyze", "needs FILE and --channel%s", "");
  hz_error err = {0};
  double *x, fs;
  long nrow;
  if (hz_run_file_channel(file, chan, &x, &nrow, NULL, &fs, &err)) return hz_cli_fail(&err);
  hz_signal_stats st;
  hz_signal_statistics(x, nrow, &st);
  hz_spectrum sp, env;
  if (hz_amplitude_spectrum(x, nrow, fs, &sp) || hz_envelope_spectrum(x, nrow, fs, lo, hi, &env)) {
    fprintf(stderr, "hertz: error: %s: too few samples to analyse\n", file);
    free(x);
    return 1;
  }
  double med = hz_spectrum_median(&env, 0);
  freq* fr;
  int nf = hz_cli_sidecar_freqs(file, &fr, NULL, NULL);
  if (nf < 0) {
    free(x);
    hz_spectrum_free(&sp);
    hz_spectrum_free(&env);
    return 1;
  }
  line ls[10], le[10];
  int nls = top_lines(&sp, 1.0, ls, 10), nle = top_lines(&env, 1.0, le, 10);

  if (json) printf("{\"file\": \"%s\", \"channel\": \"%s\", \"samples\": %ld, \"fs\": %.10g, \"df\": %.10g,\n"
                   " \"band\": [%g, %g],\n \"stats\": {\"rms\": %.10g, \"peak\": %.10g, \"crest\": %.10g, \"kurtosis\": %.10g, \"mean\": %.10g},\n",
                   file, chan, nrow, fs, sp.df, lo, hi, st.rms, st.peak, st.crest, st.kurtosis, st.mean);
  else printf("%s: channel %s, %ld samples at %g Hz (resolution %.4g Hz), envelope band %g-%g Hz\n"
              "  rms %.6g  peak %.6g  crest %.4g  kurtosis %.4g  (mean %.6g)\n",
              file, chan, nrow, fs, sp.df, lo, hi, st.rms, st.peak, st.crest, st.kurtosis, st.mean);
  if (json) printf(" \"envelope_median\": %.10g,\n \"spectrum_lines\": [", med);
  else printf("  strongest spectrum lines (Hz: amplitude):");
  for (int i = 0; i < nls; i++) printf(json ? "%s[%.6g, %.6g]" : "%s %.2f: %.4g", i ? (json ? ", " : ",") : "", ls[i].f, ls[i].a);
  if (json) printf("],\n \"envelope_lines\": [");
  else printf("\n  strongest envelope lines:");
  for (int i = 0; i < nle; i++) printf(json ? "%s[%.6g, %.6g]" : "%s %.2f: %.4g", i ? (json ? ", " : ",") : "", le[i].f, le[i].a);
  if (json) printf("],\n \"characteristic\": [");
  else printf("\n  envelope at characteristic frequencies (amplitude, ratio to median %.3g):\n", med);
  int first = 1;
  for (int k = 0; k < nf; k++) {
    if (fr[k].hz <= 0) continue;
    for (int h = 1; h <= nharm; h++) {
      double at = 0, a = hz_spectrum_peak(&env, h * fr[k].hz, 1, &at);
      if (json)
        printf("%s\n  {\"element\": \"%s\", \"name\": \"%s\", \"harmonic\": %d, \"hz\": %.10g, \"found_hz\": %.10g, \"amplitude\": %.10g, \"ratio_to_median\": %.10g}",
               first ? "" : ",", fr[k].elem, fr[k].key, h, h * fr[k].hz, at, a, med > 0 ? a / med : 0);
      else
        printf("    %-18s %-5s x%d %9.3f Hz: %-11.4g (x%.1f)\n", fr[k].elem, fr[k].key, h, h * fr[k].hz, a,
               med > 0 ? a / med : 0);
      first = 0;
    }
  }
  /* sidebands around GMF harmonics: +-1..3 times every other characteristic frequency */
  if (json) printf("\n ],\n \"sidebands\": [");
  first = 1;
  for (int k = 0; k < nf; k++) {
    if (strcmp(fr[k].key, "GMF") != 0) continue;
    if (!json) printf("  sidebands around GMF harmonics of %s (spectrum amplitude):\n", fr[k].elem);
    for (int h = 1; h <= nharm; h++)
      for (int j = 0; j < nf; j++) {
        if (j == k || strcmp(fr[j].key, "GMF") == 0 || fr[j].hz <= 0) continue;
        for (int sgn = -1; sgn <= 1; sgn += 2) {
          double f0 = h * fr[k].hz + sgn * fr[j].hz, at = 0;
          double a = hz_spectrum_peak(&sp, f0, 1, &at);
          if (json)
            printf("%s\n  {\"carrier\": %d, \"by\": \"%s.%s\", \"sign\": %d, \"hz\": %.10g, \"amplitude\": %.10g}",
                   first ? "" : ",", h, fr[j].elem, fr[j].key, sgn, f0, a);
          else if (sgn < 0 || 1)
            printf("    %dxGMF %c %s.%s %9.3f Hz: %.4g\n", h, sgn < 0 ? '-' : '+', fr[j].elem, fr[j].key, f0, a);
          first = 0;
        }
      }
  }
  if (json) printf("\n ]\n}\n");
  hz_cli_freqs_free(fr, nf);
  free(x);
  hz_spectrum_free(&sp);
  hz_spectrum_free(&env);
  return 0;
}
