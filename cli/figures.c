/*
 * figures.c — the gnuplot scripts of `hertz frf`, `campbell` and `plot` (figures.h).
 *
 * Every piece of text that came from input (names, paths, units) goes through hz_gp_str or
 * hz_gp_path and is drawn with `noenhanced` (no ^ _ @ & {} markup); the writer's own text is
 * fixed single-quoted constants; numbers are printed only when finite.  A writer returns 0, or -1
 * without a usable script (a non-finite axis, an unknown terminal), before gnuplot runs.
 */
#include "figures.h"

#include <math.h>
#include <string.h>

#include "gnuplot.h"

static int terminal_ok(const char* t) {
  return t && (strcmp(t, "pngcairo") == 0 || strcmp(t, "svg") == 0);
}

/* terminal, text as text, and the output file */
static void head(FILE* gp, const char* term, int w, int h, const char* out) {
  fprintf(gp, "set terminal %s size %d,%d font 'sans,10'\nset termoption noenhanced\n",
          strcmp(term, "svg") == 0 ? "svg" : "pngcairo", w, h);
  fputs("set output ", gp);
  hz_gp_path(gp, out);
  fputc('\n', gp);
}

/* "set KEY <text> noenhanced" */
static void set_text(FILE* gp, const char* key, const char* text) {
  fprintf(gp, "set %s ", key);
  hz_gp_str(gp, text);
  fputs(" noenhanced\n", gp);
}

int hz_fig_frf_script(FILE* gp, const hz_fig_frf* s) {
  if (!terminal_ok(s->terminal) || !isfinite(s->lo) || !isfinite(s->hi) || !(s->hi > s->lo) ||
      (s->log_freq && !(s->lo > 0)))
    return -1;
  head(gp, s->terminal, 1000, 700, s->out);
  fputs("set multiplot layout 2,1 title ", gp);
  int rc = hz_gp_strf(gp, "%s: accelerance %s -> %s", s->model, s->input, s->output);
  fputs(" noenhanced\n", gp);
  /* the same frame columns in both panels: a frequency is at the same x in each */
  fprintf(gp, "set lmargin at screen %.2f\nset rmargin at screen %.2f\n", HZ_FIG_FRF_LMARGIN,
          HZ_FIG_FRF_RMARGIN);
  /* the key where the curve is low: left of the first mode on a log axis */
  fprintf(gp, "set grid\nset key top %s\n", s->log_freq ? "left" : "right");
  if (s->log_freq) fputs("set logscale x\nset format x '%g'\n", gp);
  fprintf(gp, "set xrange [%.10g:%.10g]\nset logscale y\nset format y '%%g'\nset ylabel ", s->lo,
          s->hi);
  rc |= hz_gp_strf(gp, "|a/F| (%s per %s)", s->unit, s->per);
  fputs(" noenhanced\n", gp);
  for (int k = 0; k < s->nmode; k++) {
    double f = s->modes[k];
    if (isfinite(f) && f >= s->lo && f <= s->hi)
      fprintf(gp, "set arrow from %.6g, graph 0 to %.6g, graph 1 nohead dt 2 lc rgb '#999999'\n",
              f, f);
  }
  fputs("plot ", gp);
  hz_gp_path(gp, s->data);
  fputs(" using 1:2 with lines lw 1.5 title 'hertz frf (natural frequencies dashed)'\n", gp);
  fputs("unset logscale y\nset ylabel 'phase (deg)'\nset xlabel 'frequency (Hz)'\n"
        "set yrange [-180:180]\nset ytics 90\nplot ",
        gp);
  hz_gp_path(gp, s->data);
  fputs(" using 1:3 with lines lw 1.5 notitle\nunset multiplot\n", gp);
  return rc ? -1 : 0;
}

/* eight colours that stay apart on white and from the modes' blue, seven point types without the
 * crossings' circle, four dash patterns: (l mod 8, l mod 7) repeats only after 56 lines, and the
 * dash (l / 8 mod 4) differs there, so the 64 styles are pairwise distinct */
static const char* const COLOURS[8] = {"#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                       "#8c564b", "#e377c2", "#17becf", "#7f7f7f"};
static const int POINTS[7] = {1, 2, 3, 4, 8, 10, 12};
static const int DASHES[4] = {2, 3, 4, 5};

void hz_fig_campbell_style(int l, const char** colour, int* dash, int* point) {
  if (l < 0) l = 0;
  *colour = COLOURS[l % 8];
  *point = POINTS[l % 7];
  *dash = DASHES[(l / 8) % 4];
}

int hz_fig_campbell_script(FILE* gp, const hz_fig_campbell* s) {
  double x0 = fmin(s->xmin, s->xmax), x1 = fmax(s->xmin, s->xmax);
  if (!terminal_ok(s->terminal) || !isfinite(x0) || !isfinite(x1) || !(x1 > x0) ||
      !isfinite(s->top) || !(s->top > 0) || s->nmode < 0 || s->nline < 0 || s->npoint < 1)
    return -1;
  head(gp, s->terminal, 1000, 700, s->out);
  fputs("set datafile missing 'nan'\nset key outside right top\nset grid\nset title ", gp);
  int rc = hz_gp_strf(gp, "%s: Campbell diagram", s->title);
  fputs(" noenhanced\nset xlabel ", gp);
  if (s->unit && *s->unit)
    rc |= hz_gp_strf(gp, "%s (%s)", s->param, s->unit);
  else
    hz_gp_str(gp, s->param);
  fprintf(gp, " noenhanced\nset ylabel 'frequency (Hz)'\nset xrange [%.10g:%.10g]\n"
              "set yrange [0:%.10g]\n",
          x0, x1, s->top);
  if (isfinite(s->band_lo) && isfinite(s->band_hi) && s->band_hi > s->band_lo)
    fprintf(gp,
            "set object 1 rect from graph 0, first %.10g to graph 1, first %.10g behind fc rgb "
            "'#e8e8e8' fillstyle solid 1.0 noborder\n"
            "set label 1 'band %g-%g Hz' at graph 0.01, first %.10g offset 0,0.6\n",
            s->band_lo, s->band_hi, s->band_lo, s->band_hi, s->band_hi);
  /* a marker every tenth of the points keeps the dashes readable */
  int pi = s->npoint / 10 > 1 ? s->npoint / 10 : 1;
  fputs("plot ", gp);
  int any = 0;
  for (int k = 0; k < s->nmode; k++, any = 1) {
    if (any) fputs(", ", gp);
    hz_gp_path(gp, s->data);
    fprintf(gp, " using 1:%d with lines lw 2 lc rgb '#1f4e9a' %s", k + 2,
            k ? "notitle" : "title 'natural frequencies'");
  }
  for (int l = 0; l < s->nline; l++, any = 1) {
    const char* c;
    int dt, pt;
    hz_fig_campbell_style(l, &c, &dt, &pt);
    if (any) fputs(", ", gp);
    hz_gp_path(gp, s->data);
    fprintf(gp, " using 1:%d with linespoints lw 1.2 lc rgb '%s' dt %d pt %d ps 0.8 pi %d title ",
            s->nmode + l + 2, c, dt, pt, pi);
    hz_gp_str(gp, s->line_name[l]);
    fputs(" noenhanced", gp);
  }
  if (s->nfailed > 0 && s->failed) { /* crosses on the axis */
    if (any) fputs(", ", gp);
    hz_gp_path(gp, s->failed);
    fputs(" using 1:2 with points pt 2 ps 2 lw 2 lc rgb '#c00000' title 'no operating point'", gp);
    any = 1;
  }
  if (s->ncross > 0 || !any) {
    if (any) fputs(", ", gp);
    hz_gp_path(gp, s->crossings);
    fputs(" using 1:2 with points pt 6 ps 1.5 lc rgb 'black' title 'crossings'", gp);
  }
  fputc('\n', gp);
  return rc ? -1 : 0;
}

int hz_fig_signal_data(char* buf, size_t n, const char* dir, const char* what, int k) {
  int w = snprintf(buf, n, "%s/%s%d.dat", dir, what, k);
  return w >= 0 && (size_t)w < n ? 0 : -1;
}

/* one curve per file in a panel: DIR/<what><k>.dat, titled with the file's name */
static int curves(FILE* gp, const hz_fig_signal* s, const char* what) {
  char path[4096];
  fputs("plot ", gp);
  for (int k = 0; k < s->nfile; k++) {
    if (hz_fig_signal_data(path, sizeof path, s->dir, what, k)) return -1;
    if (k) fputs(", ", gp);
    hz_gp_path(gp, path);
    fputs(" using 1:2 with lines lw 1 title ", gp);
    hz_gp_str(gp, s->file_label[k]);
    fputs(" noenhanced", gp);
  }
  fputc('\n', gp);
  return 0;
}

int hz_fig_signal_script(FILE* gp, const hz_fig_signal* s) {
  if (!terminal_ok(s->terminal) || s->nfile < 1 || !isfinite(s->emax) || !(s->emax > 0) ||
      !isfinite(s->lo) || !isfinite(s->hi))
    return -1;
  head(gp, s->terminal, 1100, 900, s->out);
  fputs("set grid\nset key top right\nset multiplot layout 3,1 title ", gp);
  hz_gp_str(gp, s->channel);
  fputs(" noenhanced\n", gp);
  /* the three panels share their frame columns */
  fputs("set lmargin at screen 0.09\nset rmargin at screen 0.97\n", gp);
  fputs("set xlabel 't (s)'\nset ylabel ", gp);
  hz_gp_str(gp, s->channel);
  fputs(" noenhanced\n", gp);
  int rc = curves(gp, s, "wave");
  /* 10^{n} tic labels need enhanced text; every title in the panel stays noenhanced */
  fputs("set xlabel 'frequency (Hz)'\nset ylabel 'amplitude'\nset logscale y\n"
        "set format y '10^{%L}'\nset termoption enhanced\n",
        gp);
  rc |= curves(gp, s, "spec");
  fputs("unset logscale y\nset format y '%g'\nset termoption noenhanced\n", gp);
  for (int j = 0; j < s->nmark; j++) {
    double f = s->mark[j].hz;
    if (!isfinite(f)) continue;
    int n = j + 1;
    fprintf(gp, "set arrow %d from %.6g, graph 0 to %.6g, graph 1 nohead dt 2 lc rgb '#aa3333'\n",
            n, f, f);
    fprintf(gp, "set label %d ", n);
    hz_gp_str(gp, s->mark[j].text);
    /* hanging down from the top of the frame, so that it stays inside the panel */
    fprintf(gp, " noenhanced at %.6g, graph 0.98 right rotate by 90 offset 0.6,0 font ',8' tc rgb "
                "'#aa3333'\n",
            f);
  }
  fprintf(gp, "set xrange [0:%.10g]\nset xlabel ", s->emax);
  hz_gp_strf(gp, "frequency (Hz), envelope of %g-%g Hz", s->lo, s->hi);
  fputs(" noenhanced\nset ylabel 'envelope amplitude'\n", gp);
  rc |= curves(gp, s, "env");
  fputs("unset multiplot\n", gp);
  return rc ? -1 : 0;
}

int hz_fig_trend_script(FILE* gp, const hz_fig_trend* s) {
  if (!terminal_ok(s->terminal)) return -1;
  head(gp, s->terminal, 1100, 500, s->out);
  fputs("set grid\nset key top right\nset multiplot layout 1,2 title ", gp);
  int rc = hz_gp_strf(gp, "%s: %s against %s", s->channel, s->at, s->param);
  fputs(" noenhanced\n", gp);
  set_text(gp, "xlabel", s->param);
  fputs("set ylabel 'RMS'\nplot ", gp);
  hz_gp_path(gp, s->data);
  fputs(" using 1:2 with linespoints pt 7 title 'RMS'\n", gp);
  fputs("set ylabel 'envelope amplitude'\nplot ", gp);
  hz_gp_path(gp, s->data);
  fputs(" using 1:3 with linespoints pt 7 title ", gp);
  rc |= hz_gp_strf(gp, "%d x %s", s->harmonic, s->at);
  fputs(" noenhanced\nunset multiplot\n", gp);
  return rc ? -1 : 0;
}
