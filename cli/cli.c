/*
 * cli.c — the `hertz` command: what the commands share (loading a model with --set overrides,
 * number parsing, one-line errors) and the command table.  Each command lives in its own file
 * (cli/run.c, cli/check.c, ...), parses its own flags, uses only the public API, prints a
 * one-line reason and exits non-zero on any failure.
 * Exit status: 0 ok, 1 bad input, 2 solver failure, 3 I/O, 4 out of memory.
 */
#include <errno.h>
#include <stdarg.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "hertz.h"
#include "hertz_io.h"
#include "hertz_linear.h"

int hz_cli_fail(const hz_error* err) {
  fprintf(stderr, "hertz: error: %s\n", err->msg);
  if (err->code == HZ_ERR_CANCELLED) return 130; /* as a shell reports SIGINT */
  return err->code ? err->code : 1;
}

/* Ctrl-C in the linear analyses: the first SIGINT (or SIGTERM) asks the analysis to stop at its
 * next step (hz_linear_set_cancel), which it reports as an error; a second one ends the process
 * as usual. */
static volatile sig_atomic_t interrupted;

static void on_interrupt(int sig) {
  static const char msg[] = "\nhertz: stopping at the next step (again to kill)\n";
  interrupted = 1;
  signal(sig, SIG_DFL);
  ssize_t w = write(2, msg, sizeof msg - 1);
  (void)w;
}

static int interrupt_requested(void* user) {
  (void)user;
  return interrupted != 0;
}

static void cancel_on_interrupt(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_interrupt;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  hz_linear_set_cancel(interrupt_requested, NULL);
}

int hz_cli_usage_error(const char* cmd, const char* fmt, const char* arg) {
  fprintf(stderr, "hertz %s: ", cmd);
  fprintf(stderr, fmt, arg);
  fprintf(stderr, " (see 'hertz %s --help')\n", cmd);
  return 1;
}

/* --set NAME=VALUE; the strings stay owned by argv */
int hz_cli_add_set(hz_cli_model* cm, const char* cmd, char* arg) {
  char* eq = arg ? strchr(arg, '=') : NULL;
  if (!eq || eq == arg) return hz_cli_usage_error(cmd, "--set expects NAME=VALUE, got '%s'", arg ? arg : "");
  if (cm->nset == cm->capset) {
    int cap = cm->capset ? 2 * cm->capset : 16;
    hz_override* ns = cap < (1 << 24) ? realloc(cm->sets, (size_t)cap * sizeof *ns) : NULL;
    if (!ns) return hz_cli_usage_error(cmd, "too many --set (%s)", arg);
    cm->sets = ns;
    cm->capset = cap;
  }
  *eq = 0;
  cm->sets[cm->nset].name = arg;
  cm->sets[cm->nset].value = eq + 1;
  cm->nset++;
  return 0;
}

/* Common flags of commands that take a model: --set. Returns 1 if consumed, -1 on error. */
int hz_cli_model_flag(hz_cli_model* cm, const char* cmd, int argc, char** argv, int* i) {
  const char* a = argv[*i];
  if (strcmp(a, "--set") == 0) {
    if (*i + 1 >= argc) {
      hz_cli_usage_error(cmd, "%s needs a value", a); /* prints; the caller returns 1 */
      return -1;
    }
    return hz_cli_add_set(cm, cmd, argv[++*i]) ? -1 : 1;
  }
  if (strncmp(a, "--set=", 6) == 0) return hz_cli_add_set(cm, cmd, argv[*i] + 6) ? -1 : 1;
  if (a[0] != '-' && !cm->path) {
    cm->path = a;
    return 1;
  }
  return 0;
}

char* hz_cli_printf(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  char* p = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (!p) return NULL;
  va_start(ap, fmt);
  vsnprintf(p, (size_t)n + 1, fmt, ap);
  va_end(ap);
  return p;
}

char* hz_cli_own(hz_cli_model* cm, char* s) {
  if (s && cm->nowned == cm->capowned) {
    int cap = cm->capowned ? 2 * cm->capowned : 16;
    char** no = cap < (1 << 24) ? realloc(cm->owned, (size_t)cap * sizeof *no) : NULL;
    if (!no) return free(s), NULL;
    cm->owned = no;
    cm->capowned = cap;
  }
  if (s) cm->owned[cm->nowned++] = s;
  return s;
}

int hz_cli_load(hz_cli_model* cm, const char* cmd, hz_error* err) {
  if (!cm->path) {
    fprintf(stderr, "hertz %s: a model file is required (see 'hertz %s --help')\n", cmd, cmd);
    return 1;
  }
  hz_spec* spec = hz_load_lua(cm->path, cm->sets, cm->nset, err);
  if (!spec) return hz_cli_fail(err);
  cm->model = hz_compile(spec, err);
  hz_spec_free(spec);
  if (!cm->model) return hz_cli_fail(err);
  cm->data = hz_data_new(cm->model, err);
  if (!cm->data) return hz_cli_fail(err);
  return 0;
}

void hz_cli_unload(hz_cli_model* cm) {
  hz_data_free(cm->data);
  hz_model_free(cm->model);
  cm->data = NULL;
  cm->model = NULL;
  for (int i = 0; i < cm->nowned; i++) free(cm->owned[i]);
  free(cm->owned);
  free(cm->sets);
  cm->owned = NULL;
  cm->sets = NULL;
  cm->nowned = cm->capowned = cm->nset = cm->capset = 0;
}

void hz_cli_freqs_free(hz_cli_freq* f, int n) {
  for (int i = 0; f && i < n; i++) free(f[i].elem), free(f[i].key);
  free(f);
}

int hz_cli_sidecar_freqs(const char* data_path, hz_cli_freq** out, const char* param, double* pval) {
  *out = NULL;
  if (pval) *pval = NAN;
  size_t len = strlen(data_path) + 6;
  char* side = malloc(len);
  if (!side) return fputs("hertz: error: out of memory\n", stderr), -1;
  snprintf(side, len, "%s.yaml", data_path);
  hz_sidecar sc;
  hz_error err = {0};
  int rc = hz_sidecar_read(side, &sc, &err);
  free(side);
  if (rc == HZ_ERR_IO) return 0; /* no sidecar: no frequencies */
  if (rc) return hz_cli_fail(&err), -1;
  if (param && pval) {
    const char* v = hz_sidecar_param(&sc, param);
    if (v) *pval = strtod(v, NULL);
  }
  int n = 0;
  hz_cli_freq* f = calloc((size_t)(sc.nfact ? sc.nfact : 1), sizeof *f);
  for (int i = 0; f && i < sc.nfact; i++) {
    const hz_sidecar_fact* x = &sc.fact[i];
    if (x->text || strcmp(x->unit, "Hz") != 0) continue;
    int faulty = 0; /* the element reports a defect or a spall */
    for (int j = 0; j < sc.nfact; j++)
      if (strcmp(sc.fact[j].elem, x->elem) == 0 && sc.fact[j].text &&
          (strcmp(sc.fact[j].key, "defects") == 0 || strcmp(sc.fact[j].key, "spalls") == 0))
        faulty |= strcmp(sc.fact[j].text, "none") != 0;
    f[n] = (hz_cli_freq){strdup(x->elem), strdup(x->key), x->value, faulty};
    n++;
  }
  hz_sidecar_free(&sc);
  if (!f) return fputs("hertz: error: out of memory\n", stderr), -1;
  *out = f;
  return n;
}

/* ---- the command table --------------------------------------------------------------------- */

/* One line per command: its name, what it takes (for the help), what it does.  The main help is
 * generated from this list, and each command is the function hz_cmd_NAME in cli/NAME.c: a new
 * command is that file and one line here. */
#define HZ_COMMANDS(X)                                                                                      \
  X(run, "MODEL.lua", "integrate a model and write its channels and a YAML sidecar")                       \
  X(params, "MODEL.lua", "list the model's declared parameters")                                           \
  X(check, "MODEL.lua", "validate a model: sizes, sparsity, analytic vs finite-difference Jacobian")        \
  X(freqs, "MODEL.lua", "characteristic frequencies of every bearing and mesh at the operating speed")      \
  X(analyze, "FILE", "statistics, spectrum, envelope spectrum at the characteristic frequencies")           \
  X(tvms, "MODEL.lua", "a gear mesh's time-varying mesh stiffness over a revolution, as CSV")               \
  X(plot, "FILE...", "waveform, spectrum and envelope figures (gnuplot), overlays and trends")              \
  X(compare, "H F", "summary table: healthy vs faulty RMS and envelope lines")                              \
  X(sweep, "SWEEP.yaml", "labelled datasets: every case of a sweep, in parallel, resumable")                \
  X(elements, "", "list the element types and their parameters")                                          \
  X(static, "MODEL.lua", "the operating point: static equilibrium about the nominal speeds")              \
  X(modes, "MODEL.lua", "natural frequencies, damping, mode shapes and energy shares")                    \
  X(campbell, "MODEL.lua", "natural frequencies against a swept parameter, with excitation orders")       \
  X(frf, "MODEL.lua", "linearised frequency response between two DOFs")

#define HZ_DECLARE(name, args, summary) int hz_cmd_##name(int argc, char** argv);
#define HZ_ENTRY(name, args, summary) {#name, args, summary, hz_cmd_##name},
HZ_COMMANDS(HZ_DECLARE)
static const hz_cli_command COMMANDS[] = {HZ_COMMANDS(HZ_ENTRY)};

static void main_help(FILE* f) {
  fputs("usage: hertz COMMAND [ARGS]   (hertz COMMAND --help for each)\n\n", f);
  char head[64];
  for (size_t i = 0; i < sizeof COMMANDS / sizeof *COMMANDS; i++) {
    const hz_cli_command* c = &COMMANDS[i];
    snprintf(head, sizeof head, "%s%s%s", c->name, *c->args ? " " : "", c->args);
    fprintf(f, "  %-18s %s\n", head, c->summary);
  }
  fprintf(f, "  %-18s %s\n", "--version", "print the version");
}

/* ---- warnings and progress: the library reports, the CLI prints ------------------------- */

/* Compile-time warnings as they happen, each distinct line once per process (a sweep compiles
 * the same model many times, from several threads). */
static void print_warning(void* user, hz_warning_kind k, const hz_warning* w) {
  (void)user;
  if (k != HZ_WARN_ELEMENT) return; /* run-time kinds: summed up after the run */
  static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
  static unsigned long long seen[256];
  static int nseen;
  unsigned long long h = 1469598103934665603ull;
  for (const char* c = w->msg; *c; c++) h = (h ^ (unsigned char)*c) * 1099511628211ull;
  pthread_mutex_lock(&lock);
  int dup = 0;
  for (int i = 0; i < nseen; i++) dup |= seen[i] == h;
  if (!dup && nseen < 256) seen[nseen++] = h;
  if (!dup) fprintf(stderr, "hertz: warning: %s\n", w->msg);
  pthread_mutex_unlock(&lock);
}

static void print_model_line(void* user, const char* line) {
  (void)user;
  fprintf(stderr, "hertz: model: %s\n", line);
}

void hz_cli_print_run_warnings(const hz_data* d) {
  for (int k = 0; k < HZ_NWARN; k++) {
    const hz_warning* w = hz_data_warning(d, (hz_warning_kind)k);
    if (w && w->count)
      fprintf(stderr, "hertz: warning: %s (%ld time%s in the run)\n", w->msg, w->count,
              w->count == 1 ? "" : "s");
  }
}

void hz_cli_print_progress(void* user, double t, double total, int done) {
  (void)user;
  if (done)
    fprintf(stderr, "\r%60s\r", "");
  else
    fprintf(stderr, "\r  t = %8.4f / %.4f s  (%3.0f%%)", t, total, 100.0 * t / total);
  fflush(stderr);
}

int main(int argc, char** argv) {
  if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    main_help(argc < 2 ? stderr : stdout);
    return argc < 2 ? 1 : 0;
  }
  if (strcmp(argv[1], "--version") == 0) return puts("hertz " HZ_VERSION), 0;
  hz_set_warning_hook(print_warning, NULL);
  hz_set_print_hook(print_model_line, NULL);
  static const char* const linear[] = {"static", "modes", "frf", "campbell"};
  for (size_t i = 0; i < sizeof linear / sizeof *linear; i++)
    if (strcmp(argv[1], linear[i]) == 0) cancel_on_interrupt();
  for (size_t i = 0; i < sizeof COMMANDS / sizeof *COMMANDS; i++)
    if (strcmp(argv[1], COMMANDS[i].name) == 0) return COMMANDS[i].fn(argc, argv);
  fprintf(stderr, "hertz: unknown command '%s' (see 'hertz --help')\n", argv[1]);
  return 1;
}
