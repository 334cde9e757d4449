/*
 * freqs.c — `hertz freqs`: the characteristic frequencies of every element that reports
 * them (bearings: fr, FTF, BPFO, BPFI, BSF, 2BSF; meshes: GMF and shaft frequencies) at the
 * model's operating speed, i.e. its initial velocities — a table like Table 4 of the reference
 * paper (Zeng et al. 2025).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hertz_analysis.h"

#define MAX_COLS 16
#define MAX_ROWS 64

typedef struct table {
  char cols[MAX_COLS][24];
  int ncol;
  char rows[MAX_ROWS][64];
  double val[MAX_ROWS][MAX_COLS];
  int has[MAX_ROWS][MAX_COLS];
  int nrow;
} table;

static void collect(void* user, const char* elem, const char* key, const char* text, double value,
                    const char* unit) {
  table* t = user;
  if (text || !unit || strcmp(unit, "Hz") != 0) return;
  int r = t->nrow - 1;
  if (r < 0 || strcmp(t->rows[r], elem) != 0) {
    if (t->nrow == MAX_ROWS) return;
    r = t->nrow++;
    snprintf(t->rows[r], sizeof t->rows[r], "%s", elem);
  }
  int c = 0;
  while (c < t->ncol && strcmp(t->cols[c], key) != 0) c++;
  if (c == t->ncol) {
    if (t->ncol == MAX_COLS) return;
    snprintf(t->cols[t->ncol++], sizeof t->cols[0], "%s", key);
  }
  t->val[r][c] = value;
  t->has[r][c] = 1;
}

/* Planetary sets (physics.md 13.6), from the library's hz_planetary_sets. */
static void planetary_sets(const hz_model* m) {
  hz_planetary_set sets[8];
  int n = hz_planetary_sets(m, sets, 8);
  for (int i = 0; i < n && i < 8; i++) {
    const hz_planetary_set* p = &sets[i];
    printf("\nplanetary set on %s: %d planets%s%s (Hz; rates signed, counter-clockwise positive)\n",
           p->carrier, p->planets, p->has_sun ? "" : ", no sun", p->has_ring ? "" : ", no ring");
    printf("  %-34s %10.3f\n", "mesh frequency", p->mesh_hz);
    if (p->has_sun) printf("  %-34s %10.3f\n", "sun rate", p->sun_hz);
    printf("  %-34s %10.3f\n", "carrier rate", p->carrier_hz);
    if (p->has_ring) printf("  %-34s %10.3f\n", "ring rate", p->ring_hz);
    if (p->has_planet) {
      printf("  %-34s %10.3f\n", "planet rate (absolute)", p->planet_hz);
      printf("  %-34s %10.3f\n", "planet rate relative to the carrier", p->planet_rel_hz);
    }
    printf("  %-34s %10.3f\n", "planet pass (N fc)", p->planet_pass_hz);
    if (p->has_sun) printf("  %-34s %10.3f\n", "sun tooth fault N |fs - fc|", p->sun_fault_hz);
    if (p->has_planet) {
      printf("  %-34s %10.3f\n", "planet tooth fault |fp - fc|", p->planet_fault_hz);
      printf("  %-34s %10.3f\n", "  (both faces of a tooth) 2 |fp - fc|", 2 * p->planet_fault_hz);
    }
    if (p->has_ring) printf("  %-34s %10.3f\n", "ring tooth fault N |fr - fc|", p->ring_fault_hz);
  }
}

int hz_cmd_freqs(int argc, char** argv) {
  hz_cli_model cm;
  memset(&cm, 0, sizeof cm);
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      puts("usage: hertz freqs MODEL.lua [--set NAME=VALUE]...\n\n"
           "Prints the characteristic frequencies (Hz) of every bearing and gear mesh at the\n"
           "model's operating speed (its initial shaft speeds).");
      return 0;
    }
    int r = hz_cli_model_flag(&cm, "freqs", argc, argv, &i);
    if (r < 0) return 1;
    if (!r) return hz_cli_usage_error("freqs", "unknown argument '%s'", argv[i]);
  }
  hz_error err = {0};
  int rc = hz_cli_load(&cm, "freqs", &err);
  if (rc) return hz_cli_unload(&cm), rc;
  static table t;
  memset(&t, 0, sizeof t);
  hz_model_metadata(cm.model, NULL, collect, &t);
  if (!t.nrow) {
    printf("no element of %s has characteristic frequencies\n", cm.model->name);
  } else {
    printf("%-20s", "element (Hz)");
    for (int c = 0; c < t.ncol; c++) printf(" %10s", t.cols[c]);
    printf("\n");
    for (int r = 0; r < t.nrow; r++) {
      printf("%-20s", t.rows[r]);
      for (int c = 0; c < t.ncol; c++)
        if (t.has[r][c]) printf(" %10.3f", t.val[r][c]);
        else printf(" %10s", "-");
      printf("\n");
    }
  }
  planetary_sets(cm.model);
  hz_cli_unload(&cm);
  return 0;
}
