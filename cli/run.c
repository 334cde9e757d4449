/*
 * run.c — `hertz run MODEL.lua ...` and `hertz run --from RUN.csv.yaml`: integrate a model and
 * write its channels and a YAML sidecar.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "hertz.h"
#include "hertz_io.h"
#include "hertz_measure.h"

static const char* RUN_HELP =
    "usage: hertz run MODEL.lua [--set NAME=VALUE]... [--t-end S] [--settle S] [--fs HZ]\n"
    "                 [--out FILE.csv|FILE.npy] [--solver NAME] [--linsol klu|dense|klu-full|lapack]\n"
    "                 [--rtol R] [--atol KIND=A]... [--max-steps N] [--fd-jacobian] [--quiet]\n"
    "                 [--step-log STEPS.csv] [--start initial|static] [--noise-rms A] [--seed S]\n"
    "                 [--adc-bits B --adc-range R] [--noise-channel NAME]\n"
    "       hertz run --from RUN.csv.yaml [--out FILE] [other flags override]\n"
    "\n"
    "Integrates the model and writes its channels (first column t in s) and a YAML sidecar\n"
    "FILE.yaml next to it (parameters, solver settings and statistics, element metadata).\n"
    "Defaults: t-end, settle and fs from the model's simulation{}, else 1 s, 0 s, 10 kHz;\n"
    "--out <model>.csv; cvode + klu; rtol 1e-6.  KIND is displacement, angle, velocity or\n"
    "angular_velocity; the default atol is rtol times 1e-6 m, 1e-3 rad, 1e-3 m/s, 0.1 rad/s.\n"
    "--solver NAME: an integrator of the engine's table (listed below; default cvode).\n"
    "--fd-jacobian (with --linsol dense) lets SUNDIALS difference the Jacobian, for comparison.\n"
    "--solver erk: explicit Runge-Kutta (ARKODE, Verner 8(7)), no Jacobian; for benchmarks.\n"
    "--step-log writes every accepted step (t, h, order, error-test failures so far) to a CSV\n"
    "file, to see where the steps go; it is kept when the run fails.\n"
    "--start static begins at the static equilibrium about the nominal speeds (hertz static)\n"
    "instead of the initial{} values; the default is the model's simulation{start}.\n"
    "--from repeats an earlier run from its sidecar: the same model, parameters and solver\n"
    "settings give a bit-identical data file.\n"
    "--noise-rms adds white Gaussian noise of that RMS (the channel's units) to the `sensor`\n"
    "channel (or to --noise-channel NAME; all channels when the model has no `sensor`), seeded\n"
    "by --seed (default 1); --adc-bits/--adc-range then quantise it (step range/2^bits, range\n"
    "the converter's full span).  Neither is recorded in the sidecar.  --seed is also the\n"
    "model's `seed` parameter (its random slip) when it declares one and --set does not set it.\n";

/* "seed=N", malloc'ed, for the --seed that also seeds the model */
static char* hzc_printf_seed(double seed) {
  char* s = malloc(40);
  if (s) snprintf(s, 40, "seed=%.0f", seed);
  return s;
}

static int parse_solver_flags(const char* cmd, int argc, char** argv, int* i, hz_options* o,
                              int* consumed) {
  const char* a = argv[*i];
  const char* v = *i + 1 < argc ? argv[*i + 1] : NULL;
  *consumed = 1;
  double x;
  if (strcmp(a, "--t-end") == 0 || strcmp(a, "--settle") == 0 || strcmp(a, "--fs") == 0 ||
      strcmp(a, "--rtol") == 0 || strcmp(a, "--max-steps") == 0) {
    if (!v) return hz_cli_usage_error(cmd, "%s needs a value", a);
    ++*i;
    if (strcmp(a, "--max-steps") == 0) return hz_arg_count(cmd, a, v, 1, 1L << 53, &o->max_steps);
    /* the ranges of these are the engine's (hz_run), with its messages */
    if (hz_cli_number(cmd, a, v, &x)) return 1;
    if (strcmp(a, "--t-end") == 0) o->t_end = x;
    else if (strcmp(a, "--settle") == 0) o->settle = x;
    else if (strcmp(a, "--fs") == 0) o->fs = x;
    else o->rtol = x;
    return 0;
  }
  if (strcmp(a, "--solver") == 0) {
    if (hz_solver_from_name(v, &o->solver)) {
      char msg[320];
      snprintf(msg, sizeof msg, "--solver must be %s, got '%s'", hz_solver_names(), v ? v : "");
      return hz_cli_usage_error(cmd, "%s", msg);
    }
    ++*i;
    return 0;
  }
  if (strcmp(a, "--linsol") == 0) {
    if (hz_linsol_from_name(v, &o->linsol)) {
      char msg[320];
      snprintf(msg, sizeof msg, "--linsol must be %s, got '%s'", hz_linsol_names(), v ? v : "");
      return hz_cli_usage_error(cmd, "%s", msg);
    }
    ++*i;
    return 0;
  }
  if (strcmp(a, "--atol") == 0) {
    const char* eq = v ? strchr(v, '=') : NULL;
    if (!eq) return hz_cli_usage_error(cmd, "--atol expects KIND=VALUE, got '%s'", v ? v : "");
    int k = -1;
    for (int t = 0; t < HZ_NKIND; t++)
      if (strncmp(v, hz_kind_name((hz_state_kind)t), (size_t)(eq - v)) == 0 &&
          strlen(hz_kind_name((hz_state_kind)t)) == (size_t)(eq - v))
        k = t;
    if (k < 0) return hz_cli_usage_error(cmd, "--atol: unknown kind in '%s'", v);
    if (hz_cli_number(cmd, "--atol", eq + 1, &x)) return 1;
    if (!(x > 0)) return hz_cli_usage_error(cmd, "--atol must be > 0 (%s)", v);
    o->atol[k] = x;
    ++*i;
    return 0;
  }
  if (strcmp(a, "--fd-jacobian") == 0) {
    o->fd_jacobian = 1;
    return 0;
  }
  *consumed = 0;
  return 0;
}

/* --step-log: one line per accepted step. */
static void log_step(void* user, double t, double h, int order, long netf) {
  fprintf(user, "%.17g,%.17g,%d,%ld\n", t, h, order, netf);
}

/* --from SIDECAR: the model, every parameter and the solver settings of an earlier run.  The
 * strings are kept for the life of the process (they back cm->path and cm->sets). */
static int from_sidecar(const char* path, hz_cli_model* cm, hz_options* o) {
  hz_sidecar sc;
  hz_error err = {0};
  if (hz_sidecar_read(path, &sc, &err)) return fprintf(stderr, "hertz run: --from %s\n", err.msg), 1;
  int rc = 0;
  const char* file = sc.model_abspath && access(sc.model_abspath, R_OK) == 0 ? sc.model_abspath : sc.model_file;
  if (!file || !sc.has_parameters || !sc.has_solver) {
    fprintf(stderr, "hertz run: --from %s: not a hertz sidecar (no model.file, parameters, solver)\n", path);
    rc = 1;
  } else {
    if (!(cm->path = hz_cli_own(cm, strdup(file)))) rc = 1;
    for (int i = 0; !rc && i < sc.nparam; i++) {
      const char *k = sc.param_name[i], *v = sc.param_value[i];
      char* arg = hz_cli_own(cm, malloc(strlen(k) + strlen(v) + 2));
      if (!arg) {
        rc = hz_cli_usage_error("run", "--from: out of memory reading %s", path);
        break;
      }
      sprintf(arg, "%s=%s", k, v);
      if (hz_cli_add_set(cm, "run", arg)) rc = 1;
    }
    if (!isnan(sc.rtol)) o->rtol = sc.rtol;
    if (!isnan(sc.t_end)) o->t_end = sc.t_end;
    if (!isnan(sc.settle)) o->settle = sc.settle;
    if (!isnan(sc.fs)) o->fs = sc.fs;
    if (sc.max_steps >= 0) o->max_steps = sc.max_steps;
    if (sc.integrator) {
      if (hz_solver_from_name(sc.integrator, &o->solver)) {
        fprintf(stderr, "hertz run: --from %s: unknown integrator '%s'\n", path, sc.integrator);
        rc = 1;
      }
    }
    if (sc.linear_solver && hz_linsol_from_name(sc.linear_solver, &o->linsol)) {
      fprintf(stderr, "hertz run: --from %s: unknown linear_solver '%s'\n", path, sc.linear_solver);
      rc = 1;
    }
    if (sc.start) o->start = strcmp(sc.start, "static") == 0 ? HZ_START_STATIC : HZ_START_INITIAL;
    if (sc.jacobian) o->fd_jacobian = strcmp(sc.jacobian, "finite-difference") == 0;
    for (int k = 0; k < HZ_NKIND; k++)
      if (sc.atol[k] != 0) o->atol[k] = sc.atol[k];
  }
  hz_sidecar_free(&sc);
  return rc;
}

int hz_cmd_run(int argc, char** argv) {
  hz_cli_model cm;
  memset(&cm, 0, sizeof cm);
  const char* out = NULL;
  const char* step_log = NULL;
  int quiet = 0;
  hz_measure meas; /* the measurement chain, physics.md 12.6 */
  hz_measure_init(&meas);
  double meas_seed = 1;
  int seed_given = 0;
  const char* noise_chan = NULL;
  /* options are parsed twice: flags first into a scratch, applied after the model's defaults */
  hz_options cli;
  memset(&cli, 0, sizeof cli);
  cli.rtol = cli.t_end = cli.settle = cli.fs = NAN; /* not given; what is given is checked */
  cli.max_steps = -1;
  cli.start = -1;
  cli.solver = (hz_solver)-1;
  cli.linsol = (hz_linsol)-1;
  for (int i = 2; i < argc; i++) /* --from first: later flags override what it recorded */
    if (strcmp(argv[i], "--from") == 0) {
      if (i + 1 >= argc) return hz_cli_usage_error("run", "--from needs a sidecar file%s", "");
      if (from_sidecar(argv[i + 1], &cm, &cli)) return hz_cli_unload(&cm), 1;
      argv[i] = argv[i + 1] = (char*)"";
    }
  for (int i = 2; i < argc; i++) {
    const char* a = argv[i];
    if (!*a) continue;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0)
      return printf("%sintegrators: %s\n", RUN_HELP, hz_solver_names()), 0;
    int r = hz_cli_model_flag(&cm, "run", argc, argv, &i);
    if (r < 0) return 1;
    if (r) continue;
    int consumed;
    if (parse_solver_flags("run", argc, argv, &i, &cli, &consumed)) return 1;
    if (consumed) continue;
    if (strcmp(a, "--out") == 0 || strcmp(a, "-o") == 0) {
      if (i + 1 >= argc) return hz_cli_usage_error("run", "%s needs a file name", a);
      out = argv[++i];
    } else if (strcmp(a, "--step-log") == 0) {
      if (i + 1 >= argc) return hz_cli_usage_error("run", "%s needs a file name", a);
      step_log = argv[++i];
    } else if (strcmp(a, "--start") == 0) {
      const char* v = i + 1 < argc ? argv[i + 1] : "";
      if (strcmp(v, "static") && strcmp(v, "initial"))
        return hz_cli_usage_error("run", "--start must be static or initial, got '%s'", v);
      cli.start = strcmp(v, "static") == 0 ? HZ_START_STATIC : HZ_START_INITIAL;
      i++;
    } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
      quiet = 1;
    } else if (strcmp(a, "--noise-rms") == 0 || strcmp(a, "--seed") == 0 || strcmp(a, "--adc-bits") == 0 ||
               strcmp(a, "--adc-range") == 0) {
      if (i + 1 >= argc) return hz_cli_usage_error("run", "%s needs a value", a);
      const char* v = argv[++i];
      long seed;
      if (strcmp(a, "--seed") == 0) {
        if (hz_arg_count("run", a, v, 0, 1L << 53, &seed)) return 1;
        meas_seed = (double)seed, seed_given = 1;
      } else if (strcmp(a, "--adc-bits") == 0) {
        if (hz_arg_int("run", a, v, 1, 32, &meas.bits)) return 1;
      } else if (hz_arg_real("run", a, v, 0, HUGE_VAL, 0, a[2] == 'n' ? &meas.noise_rms : &meas.range)) {
        return 1;
      }
    } else if (strcmp(a, "--noise-channel") == 0) {
      if (i + 1 >= argc) return hz_cli_usage_error("run", "%s needs a channel name", a);
      noise_chan = argv[++i];
    } else {
      return hz_cli_usage_error("run", "unknown argument '%s'", a);
    }
  }
  hz_error err = {0};
  int rc = hz_cli_load(&cm, "run", &err);
  if (rc) return hz_cli_unload(&cm), rc;
  if (seed_given) { /* --seed is also the model's `seed` (its random slip) unless --set gives one */
    int has = 0, given = 0;
    for (int i = 0; i < cm.model->nparam; i++) has |= strcmp(cm.model->param[i].name, "seed") == 0;
    for (int i = 0; i < cm.nset; i++) given |= strcmp(cm.sets[i].name, "seed") == 0;
    if (has && !given) {
      char* arg = hz_cli_own(&cm, hzc_printf_seed(meas_seed));
      if (!arg || hz_cli_add_set(&cm, "run", arg)) return hz_cli_unload(&cm), 4;
      hz_data_free(cm.data), hz_model_free(cm.model);
      cm.data = NULL, cm.model = NULL;
      if ((rc = hz_cli_load(&cm, "run", &err))) return hz_cli_unload(&cm), rc;
    }
  }
  hz_options o;
  hz_options_default(&o, cm.model);
  if (!isnan(cli.rtol)) o.rtol = cli.rtol;
  if (!isnan(cli.t_end)) o.t_end = cli.t_end;
  if (!isnan(cli.settle)) o.settle = cli.settle;
  if (!isnan(cli.fs)) o.fs = cli.fs;
  if (cli.max_steps > 0) o.max_steps = cli.max_steps;
  if (cli.start >= 0) o.start = cli.start;
  if ((int)cli.solver >= 0) o.solver = cli.solver;
  if ((int)cli.linsol >= 0) o.linsol = cli.linsol;
  o.fd_jacobian = cli.fd_jacobian;
  memcpy(o.atol, cli.atol, sizeof o.atol);
  if (!quiet && isatty(2)) o.on_progress = hz_cli_print_progress;
  if (cli.rtol == 0) return hz_cli_unload(&cm), hz_cli_usage_error("run", "--rtol must be > 0%s", "");

  if (!out) { /* <model>.csv in the current folder */
    const char* base = strrchr(cm.path, '/');
    base = base ? base + 1 : cm.path;
    char* defout = hz_cli_own(&cm, malloc(strlen(base) + 5));
    if (!defout) return hz_cli_unload(&cm), fputs("hertz: error: out of memory\n", stderr), HZ_ERR_MEMORY;
    strcpy(defout, base);
    char* dot = strrchr(defout, '.');
    if (dot) *dot = 0;
    strcat(defout, ".csv");
    out = defout;
  }
  FILE* steps = NULL;
  if (step_log) {
    if (!(steps = fopen(step_log, "w"))) {
      fprintf(stderr, "hertz run: --step-log %s: cannot write: %s\n", step_log, strerror(errno));
      return hz_cli_unload(&cm), 1;
    }
    fputs("t,h,order,err_test_fails\n", steps);
    o.on_step = log_step;
    o.on_step_user = steps;
  }
  if (hz_options_check(cm.model, &o, &err)) return rc = hz_cli_fail(&err), hz_cli_unload(&cm), rc;
  hz_writer* w = hz_writer_open(out, cm.model, (long)floor(o.t_end * o.fs + 0.5), &err); /* bounded by the check */
  if (!w) {
    if (steps) fclose(steps);
    if (err.code == HZ_ERR_INPUT) /* the library names the file; the flag is the CLI's */
      return fprintf(stderr, "hertz: error: --out %s\n", err.msg), hz_cli_unload(&cm), HZ_ERR_INPUT;
    return rc = hz_cli_fail(&err), hz_cli_unload(&cm), rc;
  }
  hz_measure_stream ms = {0};
  if (!(meas.noise_rms > 0)) meas.noise_rms = hz_measure_model_noise(cm.model); /* the model's floor */
  for (int k = 0, found = 0; noise_chan && !found; k++) {
    if (k == cm.model->nchan) {
      hz_writer_abort(w);
      if (steps) fclose(steps);
      hz_cli_unload(&cm);
      return hz_cli_usage_error("run", "--noise-channel: the model has no channel '%s'", noise_chan);
    }
    found = strcmp(cm.model->chan_name[k], noise_chan) == 0;
  }
  if (hz_measure_active(&meas)) { /* noise and ADC on the chosen channels, sample by sample */
    int* apply = calloc((size_t)cm.model->nchan + 1, sizeof *apply), found = 0;
    for (int k = 0; apply && k < cm.model->nchan; k++)
      found |= apply[k] = strcmp(cm.model->chan_name[k], noise_chan ? noise_chan : "sensor") == 0;
    for (int k = 0; apply && !found && !noise_chan && k < cm.model->nchan; k++) apply[k] = 1;
    if (apply && noise_chan && !found) {
      free(apply);
      hz_writer_abort(w);
      if (steps) fclose(steps);
      hz_cli_unload(&cm);
      return hz_cli_usage_error("run", "--noise-channel: the model has no channel '%s'", noise_chan);
    }
    if (!apply ||
        hz_measure_stream_init(&ms, &meas, cm.model, apply, (uint64_t)meas_seed, hz_writer_sample, w, &err)) {
      free(apply);
      hz_writer_abort(w);
      if (steps) fclose(steps);
      return rc = hz_cli_fail(&err), hz_cli_unload(&cm), rc;
    }
    free(apply);
  }
  rc = hz_run(cm.model, cm.data, &o, ms.next ? hz_measure_stream_sample : hz_writer_sample,
              ms.next ? (void*)&ms : (void*)w, &err);
  hz_measure_stream_free(&ms);
  hz_cli_print_run_warnings(cm.data);
  int log_failed = steps && fclose(steps);
  if (log_failed) fprintf(stderr, "hertz run: --step-log %s: write failed\n", step_log);
  if (rc || log_failed) {
    hz_writer_abort(w);
    rc = rc ? hz_cli_fail(&err) : 1;
    hz_cli_unload(&cm);
    return rc;
  }
  rc = hz_writer_commit(w, cm.model, &o, cm.data, &err);
  if (rc) return rc = hz_cli_fail(&err), hz_cli_unload(&cm), rc;
  const hz_stats* s = hz_data_stats(cm.data);
  if (!quiet)
    printf("wrote %s (%ld samples x %d channels) and %s.yaml; %s/%s: %ld steps, %ld RHS, %ld "
           "Jacobians, %.3f s wall (%.1fx real time)\n",
           out, s->samples, cm.model->nchan, out, hz_solver_name(o.solver),
           (hz_solver_flags(o.solver) & HZ_SOLVER_LINSOL) ? hz_linsol_name(o.linsol) : "explicit", s->steps, s->rhs_evals, s->jac_evals, s->wall_s,
           (o.settle + o.t_end) / (s->wall_s > 0 ? s->wall_s : 1e-9));
  hz_cli_unload(&cm);
  return 0;
}

