/*
 * static.c — `hertz static`: the operating point under the model's loads (hertz_linear.h), and
 * the flags and helpers the other linear-analysis commands share.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linear_cli.h"

int hz_cli_point_flag(const char* cmd, int argc, char** argv, int* i, hz_point_options* o) {
  const char* a = argv[*i];
  double x;
  if (strcmp(a, "--mesh-angle") == 0 || strcmp(a, "--samples") == 0) {
    if (*i + 1 >= argc) return hz_cli_usage_error(cmd, "%s needs a value", a), -1;
    const char* v = argv[++*i];
    if (strcmp(a, "--mesh-angle") == 0) {
      /* degrees of the drive; beyond a million turns the angle has lost its meaning */
      if (hz_arg_real(cmd, a, v, -HZ_CLI_MAX_ANGLE_DEG, HZ_CLI_MAX_ANGLE_DEG, 0, &x)) return -1;
      o->frozen = 1;
      o->angle = x * M_PI / 180.0;
    } else if (hz_arg_int(cmd, a, v, 1, 1000000, &o->samples)) {
      return -1;
    }
    return 1;
  }
  return 0;
}

int hz_cli_dof(const hz_model* m, const char* cmd, const char* name) {
  for (int j = 0; j < m->ndof; j++)
    if (strcmp(m->dof_name[j], name) == 0) return j;
  fprintf(stderr,
          "hertz %s: no DOF named '%s' (hertz check lists the model's sizes; DOFs are "
          "named body.x, body.theta, ...)\n",
          cmd, name);
  return -1;
}

int hz_cli_operating_point(hz_cli_model* cm, double at, hz_point_options* o, double* y,
                           hz_static_report* rep, hz_error* err) {
  const hz_model* m = cm->model;
  if (at < 0) {
    hz_static_options so;
    hz_static_options_default(&so);
    so.point = *o;
    return hz_static_solve(m, cm->data, &so, y, rep, err);
  }
  hz_options ro;
  hz_options_default(&ro, m);
  ro.settle = at, ro.fs = 1e6, ro.t_end = 1.0 / ro.fs;
  /* a model with constraints needs an integrator that handles them: the table's first (with
   * none, hz_run says so) */
  if (m->ncon) (void)hz_solver_with(HZ_SOLVER_CONSTRAINTS, &ro.solver);
  int rc = hz_run(m, cm->data, &ro, NULL, NULL, err);
  if (rc) return rc;
  memcpy(y, hz_data_state(cm->data), (size_t)m->nstate * sizeof *y);
  o->frozen = 1;
  o->angle = 0;
  o->t = ro.settle + ro.t_end;
  return 0;
}

void hz_cli_json_string(FILE* f, const char* s) {
  fputc('"', f);
  for (; *s; s++) {
    unsigned char ch = (unsigned char)*s;
    if (ch == '"' || ch == '\\')
      fprintf(f, "\\%c", ch);
    else if (ch < 0x20)
      fprintf(f, "\\u%04x", ch);
    else
      fputc(ch, f);
  }
  fputc('"', f);
}

const char* hz_cli_figure_kind(const char* cmd, const char* out) {
  size_t n = strlen(out);
  if (n > 4 && strcmp(out + n - 4, ".svg") == 0) return "svg";
  if (n > 4 && strcmp(out + n - 4, ".png") == 0) return "pngcairo";
  hz_cli_usage_error(cmd, "--plot must end in .png or .svg, got '%s'", out);
  return NULL;
}

static const char* HELP =
    "usage: hertz static MODEL.lua [--set NAME=VALUE]... [--mesh-angle DEG] [--samples N] "
    "[--json]\n"
    "\n"
    "The operating point under the model's loads: the static equilibrium about the nominal\n"
    "speeds (the model's initial velocities), solved with KINSOL on the analytic Jacobian.\n"
    "Forces are averaged over one revolution of the slowest rotating shaft (N samples, default\n"
    "1024), so a gear mesh acts with its mean stiffness; --mesh-angle freezes the machine with\n"
    "its reference DOF turned by DEG degrees instead.  A drivetrain's free rotation is fixed by\n"
    "holding the angle of a reference DOF (the rotating DOF the most elements bind: a pinion, a\n"
    "bearing's shaft; a DOF held at a prescribed speed if there is one); the torque left along\n"
    "that rotation must vanish (drive and load balance), otherwise there is no equilibrium.\n"
    "Prints the converged state, the residual, the iterations, and the mean element outputs\n"
    "(mesh force and deflection, bearing loads and loaded balls, spring forces).\n"
    "Exit status 2 when no equilibrium exists (e.g. a free body under a net load).\n";

int hz_cmd_static(int argc, char** argv) {
  hz_cli_model cm;
  memset(&cm, 0, sizeof cm);
  hz_static_options so;
  hz_static_options_default(&so);
  int json = 0;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) return fputs(HELP, stdout), 0;
    int r = hz_cli_model_flag(&cm, "static", argc, argv, &i);
    if (r < 0) return 1;
    if (r) continue;
    r = hz_cli_point_flag("static", argc, argv, &i, &so.point);
    if (r < 0) return 1;
    if (r) continue;
    if (strcmp(argv[i], "--json") == 0)
      json = 1;
    else
      return hz_cli_usage_error("static", "unknown argument '%s'", argv[i]);
  }
  hz_error err = {0};
  int rc = hz_cli_load(&cm, "static", &err);
  if (rc) return hz_cli_unload(&cm), rc;
  const hz_model* m = cm.model;
  double* y = calloc((size_t)m->nstate, sizeof *y);
  double* out = calloc((size_t)(m->nout ? m->nout : 1), sizeof *out);
  hz_static_report rep;
  if (!y || !out) {
    free(y), free(out), hz_cli_unload(&cm);
    return fputs("hertz: error: out of memory\n", stderr), 4;
  }
  rc = hz_static_solve(m, cm.data, &so, y, &rep, &err);
  if (!rc) rc = hz_point_outputs(m, cm.data, &so.point, y, out, &err);
  if (rc) {
    rc = hz_cli_fail(&err);
    free(y), free(out), hz_cli_unload(&cm);
    return rc;
  }
  const char* ref = rep.ref_dof >= 0 ? m->dof_name[rep.ref_dof] : NULL;
  if (json) {
    printf("{\"model\": ");
    hz_cli_json_string(stdout, m->name);
    printf(
        ", \"converged\": true, \"iterations\": %d, \"coarse_iterations\": %d, \"continuation_iterations\": %d, \"residual\": %.6g, \"load_scale\": %.6g, "
        "\"net_load\": %.6g, \"samples\": %d, \"window_s\": %.9g, \"reference_dof\": ",
        rep.iterations, rep.coarse_iterations, rep.continuation_iterations, rep.residual, rep.load_scale, rep.net_load, rep.samples, rep.window);
    if (ref)
      hz_cli_json_string(stdout, ref);
    else
      printf("null");
    printf(",\n \"state\": {");
    for (int j = 0; j < m->ndof; j++) {
      printf("%s\n  ", j ? "," : "");
      hz_cli_json_string(stdout, m->dof_name[j]);
      printf(": {\"q\": %.17g, \"v\": %.17g}", y[j], y[m->ndof + j]);
    }
    printf("},\n \"outputs\": {");
    int first = 1;
    for (int e = 0; e < m->nelem; e++) {
      if (!m->elem_outnum[e]) continue;
      printf("%s\n  ", first ? "" : ",");
      first = 0;
      hz_cli_json_string(stdout, m->elem_name[e]);
      printf(": {");
      for (int k = 0; k < m->elem_outnum[e]; k++) {
        int o = m->elem_outadr[e] + k;
        printf("%s", k ? ", " : "");
        hz_cli_json_string(stdout, m->out_name[o]);
        printf(": %.10g", out[o]);
      }
      printf("}");
    }
    printf("}}\n");
  } else {
    printf("model       %s (%s)\n", m->name, m->path);
    if (rep.samples > 1)
      printf("operating   mean over one revolution of the slowest shaft: %d samples over %.6g s\n",
             rep.samples, rep.window);
    else
      printf("operating   one configuration%s\n",
             so.point.frozen ? " (frozen at --mesh-angle)" : "");
    if (ref)
      printf(
          "reference   '%s' held at %.9g rad (the drivetrain's free rotation); torque left "
          "along it %.3g N*m\n",
          ref, y[rep.ref_dof], rep.net_load);
    printf("converged   %d iterations, largest mean force left %.3g (load scale %.6g)\n",
           rep.iterations, rep.residual, rep.load_scale);
    if (rep.coarse_iterations)
      printf("            after a coarse start of %d iterations on %d samples%s\n",
             abs(rep.coarse_iterations), so.coarse_samples, rep.coarse_iterations < 0 ? " (failed: full solve from the start)" : "");
    if (rep.continuation_iterations)
      printf("            then %d Newton steps with an energy line search (KINSOL's line search "
             "stalled)\n",
             rep.continuation_iterations);
    printf("\n%-22s %16s %16s\n", "DOF", "q (m | rad)", "v (m/s | rad/s)");
    for (int j = 0; j < m->ndof; j++)
      printf("%-22s %16.9g %16.9g\n", m->dof_name[j], y[j], y[m->ndof + j]);
    printf("\n%-22s %s\n", "element", "mean outputs");
    for (int e = 0; e < m->nelem; e++) {
      if (!m->elem_outnum[e]) continue;
      printf("%-22s", m->elem_name[e]);
      for (int k = 0; k < m->elem_outnum[e]; k++) {
        int o = m->elem_outadr[e] + k;
        printf(" %s %.6g%s%s", m->out_name[o], out[o], *m->out_unit[o] ? " " : "", m->out_unit[o]);
      }
      printf("\n");
    }
  }
  free(y);
  free(out);
  hz_cli_unload(&cm);
  return 0;
}
