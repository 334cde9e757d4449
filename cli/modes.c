/*
 * modes.c — `hertz modes`: natural frequencies, damping ratios, mode shapes and modal energy
 * shares of the linearised model at its operating point (hertz_linear.h, physics.md 14).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linear_cli.h"

static const char* HELP =
    "usage: hertz modes MODEL.lua [--set NAME=VALUE]... [--at static|TIME] [--count N] [--json]\n"
    "                   [--mesh-angle DEG] [--samples N] [--cluster-tol R]\n"
    "\n"
    "Linearises the model at its operating point (M diagonal, K = -df/dq, C = -df/dv from the\n"
    "analytic Jacobian) and prints each mode: natural frequency |lambda|/2pi, damping ratio,\n"
    "multiplicity (modes within relative R, default 1e-6, form one degenerate set), the\n"
    "elements with the largest shares of its strain energy and the bodies with the largest\n"
    "shares of its kinetic energy.  --at static (default): the static equilibrium about the\n"
    "nominal speeds, stiffnesses averaged over one revolution (a gear mesh at its mean\n"
    "stiffness) or frozen with --mesh-angle; --at TIME: the state a run reaches at TIME s.\n"
    "Rigid-body roots (below 1e-3 Hz) and non-oscillatory roots are counted, not listed.\n"
    "--json: {\"modes\": [{\"frequency_hz\", \"damping_ratio\", \"multiplicity\", \"shape\": "
    "{DOF:\n"
    "value}, \"energy\": {element: strain-energy share}, \"kinetic\": {body: share}}, ...]};\n"
    "shapes are real, largest entry +1 (SI units: m and rad).\n";

/* indices of the k largest values of v (n), descending */
static int top(const double* v, int n, int* idx, int k) {
  int c = 0;
  for (int i = 0; i < n; i++) {
    if (!(v[i] > 0.005)) continue;
    int p = c < k ? c++ : k;
    if (p == k && v[i] <= v[idx[k - 1]]) continue;
    if (p == k) p = k - 1;
    while (p > 0 && v[idx[p - 1]] < v[i]) idx[p] = idx[p - 1], p--;
    idx[p] = i;
  }
  return c;
}

int hz_cmd_modes(int argc, char** argv) {
  hz_cli_model cm;
  memset(&cm, 0, sizeof cm);
  hz_modes_options mo;
  hz_modes_options_default(&mo);
  int json = 0;
  double at = -1;
  for (int i = 2; i < argc; i++) {
    const char* a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) return fputs(HELP, stdout), 0;
    int r = hz_cli_model_flag(&cm, "modes", argc, argv, &i);
    if (r < 0) return 1;
    if (r) continue;
    r = hz_cli_point_flag("modes", argc, argv, &i, &mo.point);
    if (r < 0) return 1;
    if (r) continue;
    double x;
    if (strcmp(a, "--json") == 0) {
      json = 1;
    } else if (strcmp(a, "--at") == 0) {
      if (i + 1 >= argc)
        return hz_cli_usage_error("modes", "--at needs static or a time in s%s", "");
      if (hz_arg_at("modes", "--at", argv[++i], &at)) return 1;
    } else if (strcmp(a, "--count") == 0 || strcmp(a, "--cluster-tol") == 0) {
      if (i + 1 >= argc) return hz_cli_usage_error("modes", "%s needs a value", a);
      if (strcmp(a, "--count") == 0) {
        if (hz_arg_int("modes", a, argv[++i], 1, 1000000, &mo.count)) return 1;
      } else {
        if (hz_arg_real("modes", a, argv[++i], 0, 0.5, 0, &x)) return 1;
        mo.cluster_tol = x;
      }
    } else {
      return hz_cli_usage_error("modes", "unknown argument '%s'", a);
    }
  }
  hz_error err = {0};
  int rc = hz_cli_load(&cm, "modes", &err);
  if (rc) return hz_cli_unload(&cm), rc;
  const hz_model* m = cm.model;
  double* y = calloc((size_t)m->nstate, sizeof *y);
  if (!y) return hz_cli_unload(&cm), fputs("hertz: error: out of memory\n", stderr), 4;
  hz_modes_result r;
  memset(&r, 0, sizeof r);
  rc = hz_cli_operating_point(&cm, at, &mo.point, y, NULL, &err);
  if (!rc) rc = hz_modes(m, cm.data, y, &mo, &r, &err);
  free(y);
  if (rc) return rc = hz_cli_fail(&err), hz_cli_unload(&cm), rc;
  int nd = m->ndof, ne = m->nelem;
  if (json) {
    printf("{\"model\": ");
    hz_cli_json_string(stdout, m->name);
    printf(
        ", \"method\": \"%s\", \"rigid_roots\": %d, \"overdamped_roots\": %d, \"held_dofs\": %d,\n"
        " \"modes\": [",
        r.method == HZ_MODES_SYMMETRIC ? "symmetric" : "state-space", r.nrigid, r.noverdamped,
        r.nheld);
    for (int k = 0; k < r.nmode; k++) {
      printf(
          "%s\n  {\"mode\": %d, \"frequency_hz\": %.12g, \"damped_frequency_hz\": %.12g, "
          "\"damping_ratio\": %.9g, \"multiplicity\": %d, \"set\": %d,\n   \"shape\": {",
          k ? "," : "", k + 1, r.freq_hz[k], r.damped_hz[k], r.damping[k], r.multiplicity[k],
          r.set[k] + 1);
      for (int j = 0; j < nd; j++) {
        printf("%s", j ? ", " : "");
        hz_cli_json_string(stdout, m->dof_name[j]);
        printf(": %.9g", r.shape[(size_t)k * nd + j]);
      }
      printf("},\n   \"energy\": {");
      int first = 1;
      for (int e = 0; e < ne; e++) {
        double s = r.strain[(size_t)k * ne + e];
        if (s == 0) continue;
        printf("%s", first ? "" : ", ");
        first = 0;
        hz_cli_json_string(stdout, m->elem_name[e]);
        printf(": %.6g", s);
      }
      printf("},\n   \"kinetic\": {");
      first = 1;
      for (int e = 0; e < ne; e++) {
        double s = r.kinetic[(size_t)k * ne + e];
        if (s == 0) continue;
        printf("%s", first ? "" : ", ");
        first = 0;
        hz_cli_json_string(stdout, m->elem_name[e]);
        printf(": %.6g", s);
      }
      printf("}}");
    }
    printf("]}\n");
  } else {
    printf(
        "model       %s: %d DOFs, %d modes (%s problem), %d rigid-body and %d non-oscillatory "
        "roots not listed%s\n",
        m->name, nd, r.nmode,
        r.method == HZ_MODES_SYMMETRIC ? "undamped symmetric" : "damped state-space", r.nrigid,
        r.noverdamped, r.nheld ? ", constrained DOFs held" : "");
    printf("%4s %12s %9s %4s  %-44s %s\n", "mode", "f (Hz)", "zeta", "mult",
           "strain energy (largest shares)", "kinetic energy");
    for (int k = 0; k < r.nmode; k++) {
      int is[3], ik[2];
      int ns = top(r.strain + (size_t)k * ne, ne, is, 3),
          nk = top(r.kinetic + (size_t)k * ne, ne, ik, 2);
      char sb[256] = "", kb[160] = "";
      for (int q = 0; q < ns; q++)
        snprintf(sb + strlen(sb), sizeof sb - strlen(sb), "%s%s %.0f%%", q ? ", " : "",
                 m->elem_name[is[q]], 100 * r.strain[(size_t)k * ne + is[q]]);
      for (int q = 0; q < nk; q++)
        snprintf(kb + strlen(kb), sizeof kb - strlen(kb), "%s%s %.0f%%", q ? ", " : "",
                 m->elem_name[ik[q]], 100 * r.kinetic[(size_t)k * ne + ik[q]]);
      printf("%4d %12.4f %9.5f %4d  %-44s %s\n", k + 1, r.freq_hz[k], r.damping[k],
             r.multiplicity[k], sb, kb);
    }
  }
  hz_modes_free(&r);
  hz_cli_unload(&cm);
  return 0;
}
