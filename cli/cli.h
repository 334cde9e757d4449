/*
 * cli.h — what the `hertz` subcommands share: loading a model with --set overrides, number
 * parsing, and one-line error reporting.
 */
#ifndef HZ_CLI_H
#define HZ_CLI_H

#include "hertz.h"

typedef struct hz_cli_model {
  const char* path;
  hz_override* sets; /* (nset) --set overrides, grown as they come */
  int nset, capset;
  hz_model* model;
  hz_data* data;
  char** owned;      /* (nowned) strings read from a sidecar (--from), freed on unload */
  int nowned, capowned;
} hz_cli_model;

int hz_cli_fail(const hz_error* err);
int hz_cli_usage_error(const char* cmd, const char* fmt, const char* arg);

/* The numbers of the command line (cli/args.c): each parses the whole argument, prints
 * "hertz CMD: FLAG expects WHAT, got 'S'" and returns 1 when it is not what the flag takes.
 * Numbers are digits, sign, point and exponent only (no "nan", "inf", hex, spaces or trailing
 * text); counts are numbers without a fraction ("1e3" is one, "2.5" is not). */
int hz_arg_bad(const char* cmd, const char* flag, const char* what, const char* got);
/* any finite number */
int hz_cli_number(const char* cmd, const char* flag, const char* s, double* out);
/* lo <= x <= hi (lo < x with open_lo); +-HUGE_VAL for no bound */
int hz_arg_real(const char* cmd, const char* flag, const char* s, double lo, double hi,
                int open_lo, double* out);
/* a whole number lo..hi */
int hz_arg_count(const char* cmd, const char* flag, const char* s, long lo, long hi, long* out);
int hz_arg_int(const char* cmd, const char* flag, const char* s, int lo, int hi, int* out);
/* form "LO:HI" (or "A:B"): two numbers, 0 <= lo < hi, in Hz */
int hz_arg_band(const char* cmd, const char* flag, const char* s, const char* form, double* lo,
                double* hi);
/* A:B:N: finite a != b, n a whole number 2..nmax */
int hz_arg_span(const char* cmd, const char* flag, const char* s, long nmax, double* a, double* b,
                int* n);
/* I/N: whole numbers 0 <= index < count */
int hz_arg_shard(const char* cmd, const char* flag, const char* s, long* index, long* count);
/* --jobs (sweep) at most this many threads */
#define HZ_CLI_MAX_JOBS 4096
/* "static" (-1) or a time >= 0, s */
int hz_arg_at(const char* cmd, const char* flag, const char* s, double* at);
/* a comma-separated list of names (letters, digits, '_', '.'), none empty */
int hz_arg_names(const char* cmd, const char* flag, const char* s);
int hz_cli_add_set(hz_cli_model* cm, const char* cmd, char* arg);
/* printf into a new string (malloc'ed), or NULL out of memory. */
char* hz_cli_printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
/* Keeps s (malloc'ed) until hz_cli_unload; returns it, or NULL (and frees it) out of memory. */
char* hz_cli_own(hz_cli_model* cm, char* s);
int hz_cli_model_flag(hz_cli_model* cm, const char* cmd, int argc, char** argv, int* i);
int hz_cli_load(hz_cli_model* cm, const char* cmd, hz_error* err);
void hz_cli_unload(hz_cli_model* cm);

/* The characteristic frequencies (metadata with unit Hz) in the sidecar of a data file, with
 * whether their element reports a defect or spall; and, if `param` is given, that parameter's
 * value (NaN if absent).  Returns the count (0 without a sidecar, *out NULL), or -1 after printing
 * why the sidecar is unreadable.  Free with hz_cli_freqs_free. */
typedef struct hz_cli_freq {
  char* elem;
  char* key;
  double hz;
  int faulty;
} hz_cli_freq;
int hz_cli_sidecar_freqs(const char* data_path, hz_cli_freq** out, const char* param, double* pval);
void hz_cli_freqs_free(hz_cli_freq* f, int n);

/* The commands, one file each (cli/NAME.c defines hz_cmd_NAME); the table is in cli.c. */
typedef struct hz_cli_command {
  const char* name;
  const char* args;    /* what the command takes, for the main help ("MODEL.lua") */
  const char* summary; /* one line for the main help */
  int (*fn)(int argc, char** argv);
} hz_cli_command;

/* Run-time warnings counted in d (one line per kind, with its count), after a run. */
void hz_cli_print_run_warnings(const hz_data* d);
/* hz_options.on_progress for a terminal: "t = ... / ... s (..%)" on one updated line. */
void hz_cli_print_progress(void* user, double t, double total, int done);

#endif
