/*
 * frf.c — `hertz frf`: the linearised frequency response from a force on one DOF to the
 * acceleration of another (hertz_linear.h, physics.md 14.5), as CSV and a figure.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "figures.h"
#include "gnuplot.h"
#include "linear_cli.h"

static const char* HELP =
    "usage: hertz frf MODEL.lua --input DOF --output DOF [--range A:B] [--points N]\n"
    "                 [--out FILE.csv] [--plot FIG.png|svg] [--set NAME=VALUE]...\n"
    "                 [--at static|TIME] [--mesh-angle DEG] [--samples N] [--linear-freq]\n"
    "\n"
    "The accelerance of the model linearised at its operating point (as hertz modes): for each\n"
    "frequency f, x solves (K - w^2 M + i w C) x = e_in, a unit force (or moment) on the input\n"
    "DOF, and the response is the acceleration -w^2 x_out (m/s^2 per N).  Frequencies A to B Hz\n"
    "(default 1:10000) at N points (default 2000), equally spaced on a logarithmic scale when\n"
    "A > 0; --linear-freq spaces them equally in Hz instead, and draws a linear frequency axis.\n"
    "CSV columns: f_hz, re, im, magnitude, phase_deg (default --out <model>_frf.csv); --plot\n"
    "draws magnitude over phase on the same frequency axis, natural frequencies dashed.\n";

int hz_cmd_frf(int argc, char** argv) {
  hz_cli_model cm;
  memset(&cm, 0, sizeof cm);
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  const char *in_name = NULL, *out_name = NULL, *out = NULL, *fig = NULL;
  double lo = 1, hi = 10000, at = -1;
  int np = 2000, linear_freq = 0;
  for (int i = 2; i < argc; i++) {
    const char* a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) return fputs(HELP, stdout), 0;
    if (strcmp(a, "--linear-freq") == 0) {
      linear_freq = 1;
      continue;
    }
    int r = hz_cli_model_flag(&cm, "frf", argc, argv, &i);
    if (r < 0) return 1;
    if (r) continue;
    r = hz_cli_point_flag("frf", argc, argv, &i, &mo.point);
    if (r < 0) return 1;
    if (r) continue;
    if (i + 1 >= argc)
      return hz_cli_usage_error("frf", "unknown argument or missing value '%s'", a);
    const char* v = argv[++i];
    if (strcmp(a, "--input") == 0)
      in_name = v;
    else if (strcmp(a, "--output") == 0)
      out_name = v;
    else if (strcmp(a, "--out") == 0)
      out = v;
    else if (strcmp(a, "--plot") == 0)
      fig = v;
    else if (strcmp(a, "--range") == 0) {
      if (hz_arg_band("frf", a, v, "A:B", &lo, &hi)) return 1;
    } else if (strcmp(a, "--points") == 0) {
      if (hz_arg_int("frf", a, v, 2, 1000000, &np)) return 1;
    } else if (strcmp(a, "--at") == 0) {
      if (hz_arg_at("frf", a, v, &at)) return 1;
    } else {
      return hz_cli_usage_error("frf", "unknown argument '%s'", a);
    }
  }
  if (!in_name || !out_name)
    return hz_cli_usage_error("frf", "needs --input DOF and --output DOF%s", "");
  const char* kind = fig ? hz_cli_figure_kind("frf", fig) : "";
  if (!kind) return 1;
  hz_error err = {0};
  int rc = hz_cli_load(&cm, "frf", &err);
  if (rc) return hz_cli_unload(&cm), rc;
  const hz_model* m = cm.model;
  int din = hz_cli_dof(m, "frf", in_name), dout = hz_cli_dof(m, "frf", out_name);
  if (din < 0 || dout < 0) return hz_cli_unload(&cm), 1;
  char defout[512];
  if (!out) {
    const char* base = strrchr(cm.path, '/');
    snprintf(defout, sizeof defout, "%s", base ? base + 1 : cm.path);
    char* dot = strrchr(defout, '.');
    if (dot) *dot = 0;
    strncat(defout, "_frf.csv", sizeof defout - strlen(defout) - 1);
    out = defout;
  }
  double* y = calloc((size_t)m->nstate, sizeof *y);
  double* f = malloc((size_t)np * sizeof *f);
  double* re = malloc((size_t)np * sizeof *re);
  double* im = malloc((size_t)np * sizeof *im);
  hz_linearization lin;
  memset(&lin, 0, sizeof lin);
  hz_modes_result r;
  memset(&r, 0, sizeof r);
  if (!y || !f || !re || !im) {
    rc = 4;
    fputs("hertz: error: out of memory\n", stderr);
    goto done;
  }
  /* a logarithmic grid resolves the low modes as well as the high ones (a mode's half-power
   * width grows with its frequency); a range from 0 Hz can only be linear */
  int log_freq = !linear_freq && lo > 0;
  for (int k = 0; k < np; k++)
    f[k] = log_freq ? lo * pow(hi / lo, (double)k / (np - 1)) : lo + (hi - lo) * k / (np - 1);
  f[np - 1] = hi;
  rc = hz_cli_operating_point(&cm, at, &mo.point, y, NULL, &err);
  if (!rc) rc = hz_linearize(m, cm.data, y, &mo.point, &lin, &err);
  if (!rc) rc = hz_frf(m, &lin, din, dout, f, np, re, im, &err);
  /* the natural frequencies only mark the figure: a model too big for the eigen-solve still
   * gets its response */
  if (!rc && fig && hz_modes_of(m, &lin, &mo, &r, &err)) {
    if (err.code == HZ_ERR_CANCELLED) rc = err.code;
    else fprintf(stderr, "hertz frf: warning: natural frequencies not marked: %s\n", err.msg);
  }
  if (rc) {
    rc = hz_cli_fail(&err);
    goto done;
  }
  FILE* csv = fopen(out, "w");
  if (!csv) {
    fprintf(stderr, "hertz frf: cannot write %s: %s\n", out, strerror(errno));
    rc = 3;
    goto done;
  }
  const char* unit = m->dof_kind[dout] == HZE_ANGLE ? "rad/s^2" : "m/s^2";
  const char* per = m->dof_kind[din] == HZE_ANGLE ? "N*m" : "N";
  fprintf(csv, "f_hz,re,im,magnitude,phase_deg\n");
  for (int k = 0; k < np; k++)
    fprintf(csv, "%.10g,%.10g,%.10g,%.10g,%.6f\n", f[k], re[k], im[k], hypot(re[k], im[k]),
            atan2(im[k], re[k]) * 180 / M_PI);
  if (fclose(csv)) {
    fprintf(stderr, "hertz frf: write failed: %s\n", out);
    rc = 3;
    goto done;
  }
  int ipk = 0;
  for (int k = 1; k < np; k++)
    if (hypot(re[k], im[k]) > hypot(re[ipk], im[ipk])) ipk = k;
  printf(
      "wrote %s: accelerance %s -> %s (%s per %s), %d frequencies %g-%g Hz; largest %.4g at %.2f "
      "Hz\n",
      out, in_name, out_name, unit, per, np, lo, hi, hypot(re[ipk], im[ipk]), f[ipk]);
  if (fig) {
    /* the figure reads its own data file in a private folder, not the CSV named by --out */
    char dir[64], script[96], data[96];
    if (hz_gp_tmpdir(dir, sizeof dir, "frf")) {
      rc = 3;
      goto done;
    }
    snprintf(script, sizeof script, "%s/frf.gp", dir);
    snprintf(data, sizeof data, "%s/frf.dat", dir);
    FILE* d = fopen(data, "w");
    FILE* gp = fopen(script, "w");
    if (d)
      for (int k = 0; k < np; k++)
        fprintf(d, "%.10g %.10g %.6f\n", f[k], hypot(re[k], im[k]),
                atan2(im[k], re[k]) * 180 / M_PI);
    hz_fig_frf s = {.terminal = kind, .out = fig, .data = data, .model = m->name,
                    .input = in_name, .output = out_name, .unit = unit, .per = per, .lo = lo,
                    .hi = hi, .log_freq = log_freq, .modes = r.freq_hz, .nmode = r.nmode};
    int bad = !d || !gp || hz_fig_frf_script(gp, &s);
    if (d && fclose(d)) bad = 1;
    if (gp && fclose(gp)) bad = 1;
    if (bad)
      fprintf(stderr, "hertz: error: cannot write the figure's script in %s\n", dir);
    else if ((bad = hz_cli_gnuplot("frf", script)))
      fprintf(stderr, "hertz: error: gnuplot failed (scripts/setup.sh installs gnuplot-nox)\n");
    hz_gp_rmdir(dir);
    if (bad) {
      rc = 3;
      goto done;
    }
    printf("wrote %s\n", fig);
  }
done:
  free(y);
  free(f);
  free(re);
  free(im);
  hz_linearization_free(&lin);
  hz_modes_free(&r);
  hz_cli_unload(&cm);
  return rc;
}
