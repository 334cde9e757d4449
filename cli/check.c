/*
 * check.c — `hertz check MODEL.lua`: sizes, sparsity, analytic vs finite-difference Jacobian.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hertz_linear.h"

static const char* CHECK_HELP =
    "usage: hertz check MODEL.lua [--set NAME=VALUE]... [--tol T] [--at S]\n"
    "\n"
    "Compiles the model and prints its DOF, state and element counts, the Jacobian's nonzeros,\n"
    "and the worst relative difference between the analytic and a central finite-difference\n"
    "Jacobian at the state runs start from (the static operating point for a model with\n"
    "simulation{start = \"static\"}, else the initial values), or with --at S at the state the\n"
    "model reaches after S seconds (contacts loaded, shafts turned).  Fails when that\n"
    "difference exceeds --tol (default 1e-4) or when a finite-difference entry lies outside the\n"
    "declared pattern; the elements behind the worst entry are listed with their shares.\n"
    "Where contacts sit exactly at their edge (a kink of the force), the differences converge\n"
    "only slowly: they are extrapolated to their limit, and the entries are counted as kinks\n"
    "with the order of that convergence (h^0.5 for ball contacts, h^(1/9) for rollers).\n";

static void print_share(void* user, int e, double analytic, double fd) {
  const hz_model* m = user;
  printf("  element   '%s' (%s, %s): analytic %.6g, finite difference %.6g\n", m->elem_name[e],
         m->elem_type[e]->name, m->elem_src[e], analytic, fd);
}

int hz_cmd_check(int argc, char** argv) {
  hz_cli_model cm;
  memset(&cm, 0, sizeof cm);
  double tol = 1e-4, at = 0.0;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
      return fputs(CHECK_HELP, stdout), 0;
    if (strcmp(argv[i], "--at") == 0) {
      if (i + 1 >= argc) return hz_cli_usage_error("check", "--at needs a time in s%s", "");
      if (hz_arg_real("check", "--at", argv[++i], 0, HUGE_VAL, 0, &at)) return 1;
      continue;
    }
    int r = hz_cli_model_flag(&cm, "check", argc, argv, &i);
    if (r < 0) return 1;
    if (r) continue;
    if (strcmp(argv[i], "--tol") == 0 && i + 1 < argc) {
      if (hz_arg_real("check", "--tol", argv[++i], 0, HUGE_VAL, 1, &tol)) return 1;
    } else {
      return hz_cli_usage_error("check", "unknown argument '%s'", argv[i]);
    }
  }
  hz_error err = {0};
  int rc = hz_cli_load(&cm, "check", &err);
  if (rc) return hz_cli_unload(&cm), rc;
  const hz_model* m = cm.model;
  printf("model       %s (%s)\n", m->name, m->path);
  printf("DOFs        %d\n", m->ndof);
  if (m->nzstate)
    printf("states      %d (%d displacements/angles, %d velocities, %d element states, %d multipliers)\n",
           m->nstate, m->ndof, m->ndof, m->nzstate, m->ncon);
  else
    printf("states      %d (%d displacements/angles, %d velocities, %d multipliers)\n", m->nstate,
           m->ndof, m->ndof, m->ncon);
  printf("elements    %d:", m->nelem);
  for (int t = 0; t < hz_type_count(); t++) {
    int c = 0;
    for (int e = 0; e < m->nelem; e++) c += m->elem_type[e] == hz_type_at(t);
    if (c) printf(" %s %d", hz_type_at(t)->name, c);
  }
  printf("\n");
  printf("channels    %d\n", m->nchan);
  printf("jacobian    %d nonzeros of %ld (%.2f%%)\n", m->nnz, (long)m->nstate * m->nstate,
         100.0 * m->nnz / ((double)m->nstate * m->nstate));
  double* y = calloc((size_t)m->nstate, sizeof *y);
  hz_jac_report rep;
  if (y) hz_initial_state(m, y);
  if (y && at == 0 && m->start == HZ_START_STATIC) { /* where the model's runs begin */
    hz_static_options so;
    hz_static_options_default(&so);
    hz_error serr = {0};
    if (hz_static_solve(m, cm.data, &so, y, NULL, &serr)) {
      /* the Jacobian can still be checked where the elements start; the run would fail here */
      hz_initial_state(m, y);
      printf("state       the initial values: the static start failed (%s)\n", serr.msg);
    } else {
      printf("state       the static operating point (simulation start = \"static\")\n");
    }
  }
  if (y && at > 0) { /* integrate to the requested time with the default solver; one sample */
    hz_options o;
    hz_options_default(&o, m);
    /* the run ends at settle + t_end: settle to `at`, then one sample 1 us later */
    o.settle = at, o.fs = 1e6, o.t_end = 1.0 / o.fs;
    /* constraints: the table's first integrator that handles them (with none, hz_run says so) */
    if (m->ncon) (void)hz_solver_with(HZ_SOLVER_CONSTRAINTS, &o.solver);
    if (hz_run(m, cm.data, &o, NULL, NULL, &err)) {
      free(y);
      rc = hz_cli_fail(&err);
      hz_cli_unload(&cm);
      return rc;
    }
    memcpy(y, hz_data_state(cm.data), (size_t)m->nstate * sizeof *y);
    at = o.settle + o.t_end;
    printf("state       after %.9g s (%ld steps)\n", at, hz_data_stats(cm.data)->steps);
  }
  if (!y || hz_consistent_multipliers(m, cm.data, at, y, &err) ||
      hz_jac_check(m, cm.data, at, y, &rep)) {
    free(y);
    if (!err.code) snprintf(err.msg, sizeof err.msg, "the Jacobian check could not evaluate the model at t = 0"), err.code = HZ_ERR_INPUT;
    rc = hz_cli_fail(&err);
    hz_cli_unload(&cm);
    return rc;
  }
  char rn[128], cn[128];
  if (rep.worst_row >= 0)
    printf("fd check    worst relative difference %.3g at d %s / d %s (analytic %.6g, finite "
           "difference %.6g)\n", rep.worst_rel, hz_state_name(m, rep.worst_row, rn, sizeof rn),
           hz_state_name(m, rep.worst_col, cn, sizeof cn), rep.worst_analytic, rep.worst_fd);
  else
    printf("fd check    worst relative difference 0\n");
  if (rep.slow)
    printf("kinks       %d entr%s where the force is not smooth (a contact exactly at its edge): the "
           "differences converge to the analytic value like h^%.2f, e.g. d %s / d %s\n",
           rep.slow, rep.slow == 1 ? "y" : "ies", rep.slow_order,
           hz_state_name(m, rep.slow_row, rn, sizeof rn), hz_state_name(m, rep.slow_col, cn, sizeof cn));
  if (rep.one_sided)
    printf("            %d of them where the slope jumps (a linear contact exactly at its edge, e.g. "
           "an unloaded gear mesh): the analytic value is one side's, or the open contact's 0\n",
           rep.one_sided);
  if (rep.missing) {
    printf("pattern     %d entries outside the declared pattern, e.g. d %s / d %s = %.3g\n",
           rep.missing, hz_state_name(m, rep.missing_row, rn, sizeof rn),
           hz_state_name(m, rep.missing_col, cn, sizeof cn), rep.missing_value);
    fprintf(stderr, "hertz: error: the declared Jacobian pattern misses %d entries\n", rep.missing);
    rc = 1;
  } else {
    printf("pattern     complete\n");
  }
  if (rep.worst_rel > tol) {
    /* name the elements behind the worst entry, each with its share */
    hz_jac_blame(m, cm.data, at, y, rep.worst_row, rep.worst_col, print_share, (void*)m);
    fprintf(stderr, "hertz: error: analytic and finite-difference Jacobians differ by %.3g (> %g)\n",
            rep.worst_rel, tol);
    rc = 1;
  }
  free(y);
  hz_cli_unload(&cm);
  return rc;
}
