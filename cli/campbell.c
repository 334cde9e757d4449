/*
 * campbell.c — `hertz campbell`: natural frequencies against a swept model parameter, with the
 * excitation orders of `hertz freqs` (GMF and harmonics, BPFO, BPFI, 2BSF, ...) and where they
 * cross (hertz_linear.h, physics.md 14.6).  CSV, a list of crossings, and a gnuplot figure.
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

#define MAX_LINES 64
#define MAX_POINTS 2000

static const char* HELP =
    "usage: hertz campbell MODEL.lua --param NAME --range A:B:N [--count M] [--orders KEYS]\n"
    "                      [--harmonics H] [--out FILE.csv] [--plot FIG.png|svg] [--fmax HZ]\n"
    "                      [--band LO:HI] [--set NAME=VALUE]... [--mesh-angle DEG] [--samples N]\n"
    "\n"
    "For N values of the model parameter NAME from A to B: the static operating point and the\n"
    "lowest M (default 12) natural frequencies of the linearisation (as hertz modes), and the\n"
    "characteristic frequencies of hertz freqs at that point.  Excitation lines: KEYS (default\n"
    "GMF,BPFO,BPFI,2BSF, comma-separated) of every element that reports them, harmonics 1..H\n"
    "(default 3) of GMF and 1 of the others.  CSV (default <model>_campbell.csv): the parameter,\n"
    "mode_1..mode_M (Hz), then one column per excitation line, then converged (0 where the\n"
    "model or its operating point failed at that value: no modes there, a warning, and the\n"
    "diagram goes on; exit 2 only when every value fails); the crossings of every line with\n"
    "every mode (linear interpolation) are printed and written to FILE.crossings.csv.  --plot\n"
    "draws the diagram (modes solid, excitation lines dashed, crossings circled) up to --fmax,\n"
    "with the band LO-HI Hz (e.g. the envelope band) shaded.\n";

typedef struct lines {
  char name[MAX_LINES][128];
  char elem[MAX_LINES][64];
  char key[MAX_LINES][24];
  int harmonic[MAX_LINES];
  int n;
  double* val; /* (MAX_LINES x npoints) */
  int point;
  const char* keys;
  int harmonics;
} lines;

static int wanted(const char* keys, const char* key) {
  char list[1024];
  snprintf(list, sizeof list, "%s", keys);
  for (char* t = strtok(list, ","); t; t = strtok(NULL, ","))
    if (strcmp(t, key) == 0) return 1;
  return 0;
}

static void collect(void* user, const char* elem, const char* key, const char* text, double value,
                    const char* unit) {
  lines* L = user;
  if (text || !unit || strcmp(unit, "Hz") != 0 || !wanted(L->keys, key)) return;
  int nh = strcmp(key, "GMF") == 0 ? L->harmonics : 1;
  for (int h = 1; h <= nh; h++) {
    int i = 0;
    while (i < L->n &&
           !(strcmp(L->elem[i], elem) == 0 && strcmp(L->key[i], key) == 0 && L->harmonic[i] == h))
      i++;
    if (i == L->n) {
      if (L->n == MAX_LINES) return;
      snprintf(L->elem[i], sizeof L->elem[i], "%s", elem);
      snprintf(L->key[i], sizeof L->key[i], "%s", key);
      snprintf(L->name[i], sizeof L->name[i], "%.63s.%.23s%s%d", elem, key, "x", h);
      L->harmonic[i] = h;
      L->n++;
    }
    L->val[(size_t)i * MAX_POINTS + L->point] = h * value;
  }
}

/* the unit the model declares for its parameter `name`, for the figure's axis ("" if none) */
static void param_unit(const hz_model* m, const char* name, char* unit, size_t n) {
  for (int i = 0; i < m->nparam; i++)
    if (strcmp(m->param[i].name, name) == 0) snprintf(unit, n, "%s", m->param[i].unit);
}

static void put_value(FILE* f, double v) {
  if (isfinite(v))
    fprintf(f, " %.10g", v);
  else
    fputs(" nan", f);
}

/* The figure: its own data files (the curves, the crossings) and script in a private folder. */
static int campbell_figure(const char* fig, const char* kind, const char* model, const char* param,
                           const char* unit, const double* p, const double* fm, int np, int nmode,
                           const lines* L, double a, double b, double fcap, double band_lo,
                           double band_hi, const char* failed) {
  char dir[64], script[96], data[96], cross[96], fail[96];
  if (hz_gp_tmpdir(dir, sizeof dir, "campbell")) return 3;
  snprintf(script, sizeof script, "%s/c.gp", dir);
  snprintf(data, sizeof data, "%s/c.dat", dir);
  snprintf(cross, sizeof cross, "%s/x.dat", dir);
  snprintf(fail, sizeof fail, "%s/f.dat", dir);
  double top = fcap;
  if (!(top > 0)) {
    for (size_t k = 0; k < (size_t)nmode * np; k++)
      if (isfinite(fm[k])) top = fmax(top, fm[k]);
    top = top > 0 ? 1.1 * top : 1;
  }
  FILE* d = fopen(data, "w");
  FILE* x = fopen(cross, "w");
  FILE* gp = fopen(script, "w");
  FILE* fl = fopen(fail, "w");
  int ncross = 0, nfail = 0;
  const char* names[MAX_LINES];
  for (int l = 0; l < L->n; l++) names[l] = L->name[l];
  if (d && x) {
    for (int i = 0; i < np; i++) {
      fprintf(d, "%.10g", p[i]);
      for (int k = 0; k < nmode; k++) put_value(d, fm[(size_t)k * np + i]);
      for (int l = 0; l < L->n; l++) put_value(d, L->val[(size_t)l * MAX_POINTS + i]);
      fputc('\n', d);
    }
    double cp[16], cf[16];
    for (int l = 0; l < L->n; l++)
      for (int k = 0; k < nmode; k++) {
        int nc = hz_campbell_crossings(p, fm + (size_t)k * np, L->val + (size_t)l * MAX_POINTS,
                                       np, cp, cf, 16);
        for (int c = 0; c < nc && c < 16; c++, ncross++) fprintf(x, "%.10g %.10g\n", cp[c], cf[c]);
      }
  }
  for (int i = 0; fl && i < np; i++)
    if (failed[i]) fprintf(fl, "%.10g 0\n", p[i]), nfail++;
  hz_fig_campbell s = {.terminal = kind, .out = fig, .data = data, .crossings = cross,
                       .failed = fail, .nfailed = nfail,
                       .title = model, .param = param, .unit = unit, .xmin = a, .xmax = b,
                       .top = top, .npoint = np, .nmode = nmode, .nline = L->n, .ncross = ncross,
                       .line_name = names, .band_lo = band_lo, .band_hi = band_hi};
  int bad = !d || !x || !gp || !fl || hz_fig_campbell_script(gp, &s);
  if (fl && fclose(fl)) bad = 1;
  if (d && fclose(d)) bad = 1;
  if (x && fclose(x)) bad = 1;
  if (gp && fclose(gp)) bad = 1;
  if (bad)
    fprintf(stderr, "hertz: error: cannot write the figure's script in %s\n", dir);
  else if ((bad = hz_cli_gnuplot("campbell", script)))
    fprintf(stderr, "hertz: error: gnuplot failed (scripts/setup.sh installs gnuplot-nox)\n");
  hz_gp_rmdir(dir);
  if (bad) return 3;
  printf("wrote %s\n", fig);
  return 0;
}

/* the frequency keys the model's elements report (what --orders may name), comma-separated */
typedef struct known_keys {
  char list[1024];
} known_keys;

static void known_key(void* user, const char* elem, const char* key, const char* text,
                      double value, const char* unit) {
  known_keys* k = user;
  (void)elem, (void)value;
  if (text || !unit || strcmp(unit, "Hz") != 0 || wanted(k->list, key)) return;
  size_t n = strlen(k->list);
  if (n + strlen(key) + 3 < sizeof k->list)
    snprintf(k->list + n, sizeof k->list - n, "%s%s", n ? "," : "", key);
}

/* Every key of --orders is one some element of the model reports, or an error listing those. */
static int check_orders(hz_cli_model* cm, const char* keys) {
  hz_error err = {0};
  int rc = hz_cli_load(cm, "campbell", &err);
  if (rc) return rc;
  known_keys k;
  k.list[0] = 0;
  hz_model_metadata(cm->model, NULL, known_key, &k);
  hz_data_free(cm->data), hz_model_free(cm->model);
  cm->data = NULL, cm->model = NULL;
  char t[256];
  for (const char* p = keys; *p;) { /* not strtok: wanted() uses it */
    size_t n = strcspn(p, ",");
    snprintf(t, sizeof t, "%.*s", (int)n, p);
    p += n + (p[n] == ',');
    if (!wanted(k.list, t)) {
      fprintf(stderr, "hertz campbell: --orders: no element of the model reports '%s' (it has: %s)\n",
              t, *k.list ? k.list : "none");
      return 1;
    }
  }
  return 0;
}

int hz_cmd_campbell(int argc, char** argv) {
  hz_cli_model cm;
  memset(&cm, 0, sizeof cm);
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  const char *param = NULL, *out = NULL, *fig = NULL, *keys = "GMF,BPFO,BPFI,2BSF";
  double a = 0, b = 0, fcap = 0, band_lo = 0, band_hi = 0;
  int np = 0, count = 12, harmonics = 3, orders_given = 0;
  for (int i = 2; i < argc; i++) {
    const char* f = argv[i];
    if (strcmp(f, "--help") == 0 || strcmp(f, "-h") == 0) return fputs(HELP, stdout), 0;
    int r = hz_cli_model_flag(&cm, "campbell", argc, argv, &i);
    if (r < 0) return 1;
    if (r) continue;
    r = hz_cli_point_flag("campbell", argc, argv, &i, &mo.point);
    if (r < 0) return 1;
    if (r) continue;
    if (i + 1 >= argc)
      return hz_cli_usage_error("campbell", "unknown argument or missing value '%s'", f);
    const char* v = argv[++i];
    if (strcmp(f, "--param") == 0)
      param = v;
    else if (strcmp(f, "--out") == 0)
      out = v;
    else if (strcmp(f, "--plot") == 0)
      fig = v;
    else if (strcmp(f, "--orders") == 0) {
      if (hz_arg_names("campbell", f, v)) return 1;
      keys = v, orders_given = 1;
    } else if (strcmp(f, "--band") == 0) {
      if (hz_arg_band("campbell", f, v, "LO:HI", &band_lo, &band_hi)) return 1;
    } else if (strcmp(f, "--range") == 0) {
      if (hz_arg_span("campbell", f, v, MAX_POINTS, &a, &b, &np)) return 1;
    } else if (strcmp(f, "--count") == 0) {
      if (hz_arg_int("campbell", f, v, 1, 1000, &count)) return 1;
    } else if (strcmp(f, "--harmonics") == 0) {
      if (hz_arg_int("campbell", f, v, 1, 1000, &harmonics)) return 1;
    } else if (strcmp(f, "--fmax") == 0) {
      if (hz_arg_real("campbell", f, v, 0, HUGE_VAL, 1, &fcap)) return 1;
    } else {
      return hz_cli_usage_error("campbell", "unknown argument '%s'", f);
    }
  }
  if (!param || np < 2)
    return hz_cli_usage_error("campbell", "needs --param NAME and --range A:B:N%s", "");
  if (!cm.path) return hz_cli_usage_error("campbell", "a model file is required%s", "");
  const char* kind = fig ? hz_cli_figure_kind("campbell", fig) : "";
  if (!kind) return 1;
  int orc = orders_given ? check_orders(&cm, keys) : 0;
  if (orc) return hz_cli_unload(&cm), orc;
  mo.count = count;
  char defout[512], xout[600];
  if (!out) {
    const char* base = strrchr(cm.path, '/');
    snprintf(defout, sizeof defout, "%s", base ? base + 1 : cm.path);
    char* dot = strrchr(defout, '.');
    if (dot) *dot = 0;
    strncat(defout, "_campbell.csv", sizeof defout - strlen(defout) - 1);
    out = defout;
  }
  snprintf(xout, sizeof xout, "%s", out);
  char* dot = strrchr(xout, '.');
  if (dot && strcmp(dot, ".csv") == 0) *dot = 0;
  strncat(xout, ".crossings.csv", sizeof xout - strlen(xout) - 1);

  static lines L;
  memset(&L, 0, sizeof L);
  L.keys = keys;
  L.harmonics = harmonics;
  double* p = malloc((size_t)np * sizeof *p);
  double* fm = malloc((size_t)count * np * sizeof *fm); /* (count x np), NAN where absent */
  L.val = malloc((size_t)MAX_LINES * MAX_POINTS * sizeof *L.val);
  int rc = 0, nmode = 0;
  if (!p || !fm || !L.val) {
    free(p), free(fm), free(L.val);
    return fputs("hertz: error: out of memory\n", stderr), 4;
  }
  for (size_t k = 0; k < (size_t)MAX_LINES * MAX_POINTS; k++) L.val[k] = NAN;
  for (size_t k = 0; k < (size_t)count * np; k++) fm[k] = NAN;
  char value[64], unit[64] = "";
  /* one more override slot, for the swept parameter: hz_cli_add_set grows the list */
  char* slot = hz_cli_own(&cm, strdup("_=_"));
  if (!slot || hz_cli_add_set(&cm, "campbell", slot)) {
    free(p), free(fm), free(L.val);
    return hz_cli_unload(&cm), 4;
  }
  int base_nset = cm.nset - 1;
  /* a value where the model or its operating point fails is marked (converged = 0 in the CSV, a
   * cross on the figure) and the diagram goes on; only a diagram with no point left fails */
  static char failed[MAX_POINTS];
  memset(failed, 0, sizeof failed);
  int nfailed = 0, lastrc = 0;
  for (int i = 0; i < np && !rc; i++) {
    p[i] = a + (b - a) * i / (np - 1);
    snprintf(value, sizeof value, "%.12g", p[i]);
    cm.sets[base_nset] = (hz_override){param, value};
    cm.nset = base_nset + 1;
    hz_error err = {0};
    rc = hz_cli_load(&cm, "campbell", &err);
    /* a value the model refuses (a fraction of a count, a value past a parameter's range) makes
     * the range wrong, not the point: the diagram stops with the model's message */
    if (rc == HZ_ERR_INPUT) break;
    if (rc) {
      if (err.code) fprintf(stderr, "hertz: warning: campbell: at %s = %s: %s\n", param, value, err.msg);
      failed[i] = 1, nfailed++, lastrc = rc, rc = 0;
      hz_data_free(cm.data), hz_model_free(cm.model);
      cm.data = NULL, cm.model = NULL;
      continue;
    }
    const hz_model* m = cm.model;
    if (!*unit) param_unit(m, param, unit, sizeof unit);
    double* y = calloc((size_t)m->nstate, sizeof *y);
    hz_modes_result r;
    memset(&r, 0, sizeof r);
    hz_point_options po = mo.point;
    rc = y ? hz_cli_operating_point(&cm, -1, &po, y, NULL, &err) : 4;
    if (!rc) rc = hz_modes(m, cm.data, y, &mo, &r, &err);
    if (rc) {
      if (err.code) fprintf(stderr, "hertz: warning: campbell: at %s = %s: %s\n", param, value, err.msg);
      failed[i] = 1, nfailed++, lastrc = rc, rc = 0;
    } else {
      for (int k = 0; k < r.nmode && k < count; k++) fm[(size_t)k * np + i] = r.freq_hz[k];
      if (r.nmode > nmode) nmode = r.nmode < count ? r.nmode : count;
      /* the characteristic frequencies at the operating point's speeds */
      L.point = i;
      hz_model_metadata(m, y + m->ndof, collect, &L);
    }
    hz_modes_free(&r);
    free(y);
    hz_data_free(cm.data), hz_model_free(cm.model); /* the overrides stay for the next point */
    cm.data = NULL, cm.model = NULL;
  }
  hz_cli_unload(&cm);
  if (!rc && nfailed == np) {
    fprintf(stderr, "hertz: error: campbell: no value of %s from %g to %g has an operating point\n",
            param, a, b);
    rc = lastrc ? lastrc : 2;
  }
  if (rc) {
    free(p), free(fm), free(L.val);
    return rc;
  }
  /* one line per distinct curve: bearings of one type on one shaft share their frequencies */
  for (int l = L.n - 1; l > 0; l--)
    for (int o = 0; o < l; o++) {
      if (strcmp(L.key[o], L.key[l]) || L.harmonic[o] != L.harmonic[l]) continue;
      int same = 1;
      for (int i = 0; i < np && same; i++) {
        double u = L.val[(size_t)o * MAX_POINTS + i], v = L.val[(size_t)l * MAX_POINTS + i];
        same = u == v || (isnan(u) && isnan(v));
      }
      if (!same) continue;
      for (int k = l; k + 1 < L.n; k++) {
        memcpy(L.name[k], L.name[k + 1], sizeof L.name[k]);
        memcpy(L.key[k], L.key[k + 1], sizeof L.key[k]);
        memcpy(L.elem[k], L.elem[k + 1], sizeof L.elem[k]);
        L.harmonic[k] = L.harmonic[k + 1];
        memcpy(L.val + (size_t)k * MAX_POINTS, L.val + (size_t)(k + 1) * MAX_POINTS,
               MAX_POINTS * sizeof *L.val);
      }
      L.n--;
      break;
    }
  FILE* csv = fopen(out, "w");
  FILE* xc = fopen(xout, "w");
  if (!csv || !xc) {
    fprintf(stderr, "hertz campbell: cannot write %s: %s\n", csv ? xout : out, strerror(errno));
    if (csv) fclose(csv);
    if (xc) fclose(xc);
    free(p), free(fm), free(L.val);
    return 3;
  }
  fprintf(csv, "%s", param);
  for (int k = 0; k < nmode; k++) fprintf(csv, ",mode_%d", k + 1);
  for (int l = 0; l < L.n; l++) fprintf(csv, ",%s", L.name[l]);
  fprintf(csv, ",converged\n");
  for (int i = 0; i < np; i++) {
    fprintf(csv, "%.10g", p[i]);
    for (int k = 0; k < nmode; k++) fprintf(csv, ",%.10g", fm[(size_t)k * np + i]);
    for (int l = 0; l < L.n; l++) fprintf(csv, ",%.10g", L.val[(size_t)l * MAX_POINTS + i]);
    fprintf(csv, ",%d\n", !failed[i]);
  }
  fprintf(xc, "line,mode,%s,frequency_hz\n", param);
  printf("%d values of %s from %g to %g: %d modes, %d excitation lines -> %s\n", np, param, a, b,
         nmode, L.n, out);
  if (nfailed) {
    printf("no operating point at %d of %d values of %s (", nfailed, np, param);
    for (int i = 0, k = 0; i < np; i++)
      if (failed[i]) printf("%s%.10g", k++ ? ", " : "", p[i]);
    printf("): converged = 0 in the CSV, no modes there%s\n", fig ? ", crosses on the figure" : "");
  }
  int ncross = 0;
  double cp[16], cf[16];
  for (int l = 0; l < L.n; l++)
    for (int k = 0; k < nmode; k++) {
      int nc = hz_campbell_crossings(p, fm + (size_t)k * np, L.val + (size_t)l * MAX_POINTS, np, cp,
                                     cf, 16);
      for (int c = 0; c < nc && c < 16; c++) {
        if (!ncross++) printf("crossings (excitation line meets mode):\n");
        printf("  %-24s mode %-3d at %s = %-10.6g  %10.2f Hz\n", L.name[l], k + 1, param, cp[c],
               cf[c]);
        fprintf(xc, "%s,%d,%.10g,%.10g\n", L.name[l], k + 1, cp[c], cf[c]);
      }
    }
  if (!ncross) printf("no excitation line crosses the first %d modes in this range\n", nmode);
  int bad = fclose(csv) | fclose(xc);
  if (bad) {
    fprintf(stderr, "hertz campbell: write failed: %s\n", out);
    free(p), free(fm), free(L.val);
    return 3;
  }
  if (fig && campbell_figure(fig, kind, cm.path, param, unit, p, fm, np, nmode, &L, a, b, fcap,
                             band_lo, band_hi, failed))
    return free(p), free(fm), free(L.val), 3;
  free(p);
  free(fm);
  free(L.val);
  return 0;
}
