/*
 * sweep.c — `hertz sweep SWEEP.yaml --out DIR [--jobs N] [--shard I/N] [--dry-run]` and
 * `hertz sweep --merge DIR`: argument parsing, the progress bar, Ctrl-C and MPI around the
 * dataset engine (hertz_dataset.h), which does the rest (see docs/datasets.md).
 *
 * SIGINT and SIGTERM set a flag that the engine polls through its cancel callback: the running
 * cases stop and leave no trace, the finished ones stay, and the same command resumes.
 */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#ifdef HZ_WITH_MPI
#include <mpi.h>
#endif

#include "cli.h"
#include "hertz_dataset.h"

static volatile sig_atomic_t stop_requested;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}
static int cancel_cb(void* user) {
  (void)user;
  return stop_requested != 0;
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- the progress bar (stderr, when it is a terminal) ---------------------------------------- */

typedef struct bar {
  int on, started;
  long inshard; /* the shard's cases */
  double t0;
} bar;

static void draw(bar* b, long done, long total, long failed) {
  if (!b->on) return;
  double el = now() - b->t0, rate = done / (el > 0 ? el : 1e-9);
  int w = 30, fill = (int)(w * (double)done / (double)(total ? total : 1));
  char s[64];
  for (int i = 0; i < w; i++) s[i] = i < fill ? '#' : '.';
  s[w] = 0;
  double eta = rate > 0 ? (total - done) / rate : 0;
  fprintf(stderr, "\r  [%s] %ld/%ld cases, %.2f cases/s, ETA %.0f s%s   ", s, done, total, rate,
          eta, failed ? " (some failed)" : "");
  fflush(stderr);
}

/* The first call (done = 0) comes once every case validated and the folder is ready: what is not
 * in `total` was finished by an earlier run.  From then on Ctrl-C stops the run resumably. */
static void on_progress(void* user, long done, long total, long failed) {
  bar* b = user;
  if (!b->started) {
    b->started = 1;
    if (b->inshard > total)
      fprintf(stderr, "hertz sweep: resuming, %ld cases already done\n", b->inshard - total);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    b->on = isatty(2);
    b->t0 = now();
  }
  draw(b, done, total, failed);
}

/* ---- MPI: rank 0 hands out case numbers, the other ranks run them -------------------------- */

#ifdef HZ_WITH_MPI
enum { TAG_ASK = 1, TAG_CASE = 2 };

static int mpi_launched(void) {
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

/* returns the exit status; called by every rank */
static int mpi_sweep(const hz_sweep* sw, const hz_dataset_options* o, const char* out) {
  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  hz_error err = {0};
  hz_dataset* ds = hz_dataset_open(sw, o, &err);
  int status = ds ? 0 : hz_cli_fail(&err);
  if (!status && rank == 0) /* validate, prepare the folder */
    status = hz_dataset_validate(ds, &err) || hz_dataset_prepare(ds, &err) ? hz_cli_fail(&err) : 0;
  MPI_Allreduce(MPI_IN_PLACE, &status, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (status) return hz_dataset_close(ds), status;
  double t0 = now();
  long ncases;
  const long* cases = hz_dataset_cases(ds, &ncases);
  long done = 0, failed = 0;
  if (rank == 0) {
    long next = 0, skipped = 0;
    int stopped = 0;
    while (stopped < size - 1) {
      long msg;
      MPI_Status st;
      MPI_Recv(&msg, 1, MPI_LONG, MPI_ANY_SOURCE, TAG_ASK, MPI_COMM_WORLD, &st);
      long k = -1;
      while (next < ncases) {
        if (!hz_dataset_case_finished(ds, cases[next])) {
          k = cases[next++];
          break;
        }
        next++, skipped++;
      }
      if (k < 0) stopped++;
      MPI_Send(&k, 1, MPI_LONG, st.MPI_SOURCE, TAG_CASE, MPI_COMM_WORLD);
    }
    if (skipped) fprintf(stderr, "hertz sweep: resumed, %ld cases were already done\n", skipped);
  } else {
    for (;;) {
      long k, ask = rank;
      MPI_Send(&ask, 1, MPI_LONG, 0, TAG_ASK, MPI_COMM_WORLD);
      MPI_Recv(&k, 1, MPI_LONG, 0, TAG_CASE, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (k < 0) break;
      int r = hz_dataset_run_case(ds, k);
      done += r != HZ_ERR_CANCELLED;
      failed += r == 1;
    }
  }
  long tot[2] = {0, 0}, mine[2] = {done, failed};
  MPI_Reduce(mine, tot, 2, MPI_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  if (rank == 0) {
    long missing = hz_dataset_write_manifest(ds, 0, 1, &err);
    double el = now() - t0;
    printf(
        "hertz sweep (MPI, %d ranks): %ld cases run in %.1f s (%.1f cases/min), %ld failed; "
        "%s/manifest.csv\n",
        size, tot[0], el, el > 0 ? 60.0 * tot[0] / el : 0.0, tot[1], out);
    status = missing < 0 ? 3 : missing ? hz_cli_fail(&err) : tot[1] ? 2 : 0;
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  hz_dataset_close(ds);
  return status;
}
#endif

static const char* HELP =
    "usage: hertz sweep SWEEP.yaml --out DIR [--jobs N] [--shard I/N] [--dry-run]\n"
#ifdef HZ_WITH_MPI
    "       mpirun -n N hertz sweep SWEEP.yaml --out DIR   (rank 0 hands out cases)\n"
#endif

    "       hertz sweep --merge DIR\n"
    "\n"
    "Runs every case of a sweep (the full factorial of its axes) and writes a dataset folder:\n"
    "case_NNNNNN.h5 (t and the channels; labels and every parameter as attributes), a record per\n"
    "case, and manifest.csv (one row per case: id, file, status, fault label, every parameter,\n"
    "solver statistics, error message).  --jobs: worker threads (default: all cores).  An\n"
    "interrupted sweep resumes with the same command.  --shard I/N runs the cases with\n"
    "id % N == I (0 <= I < N) for batch schedulers; --merge DIR then writes manifest.csv once\n"
    "every shard's records are in DIR.  --dry-run validates every case and lists the axes.\n"
    "See docs/datasets.md for the sweep file.\n";

int hz_cmd_sweep(int argc, char** argv) {
  const char *file = NULL, *out = NULL, *merge = NULL;
  long jobs = sysconf(_SC_NPROCESSORS_ONLN), si = 0, sn = 1;
  int dry = 0;
  for (int i = 2; i < argc; i++) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) return fputs(HELP, stdout), 0;
    if (strcmp(a, "--out") == 0 && v)
      out = argv[++i];
    else if (strcmp(a, "--merge") == 0 && v)
      merge = argv[++i];
    else if (strcmp(a, "--jobs") == 0 && v) {
      if (hz_arg_count("sweep", a, argv[++i], 1, HZ_CLI_MAX_JOBS, &jobs)) return 1;
    } else if (strcmp(a, "--shard") == 0 && v) {
      if (hz_arg_shard("sweep", a, argv[++i], &si, &sn)) return 1;
    } else if (strcmp(a, "--dry-run") == 0)
      dry = 1;
    else if (a[0] != '-' && !file)
      file = a;
    else
      return hz_cli_usage_error("sweep", "unknown argument '%s'", a);
  }
  hz_error err = {0};
  if (merge) {
    if (hz_dataset_merge(merge, &err)) return hz_cli_fail(&err);
    printf("wrote %s/manifest.csv\n", merge);
    return 0;
  }
  if (!file || (!out && !dry))
    return hz_cli_usage_error("sweep", "needs SWEEP.yaml and --out DIR%s", "");
  hz_sweep sw;
  if (hz_sweep_load(file, &sw, &err)) return hz_cli_fail(&err);
  bar b = {0};
  hz_dataset_options o;
  hz_dataset_options_default(&o);
  o.out_dir = out;
  o.jobs = (int)(jobs < 1 << 20 ? jobs : 1 << 20);
  o.shard_index = si;
  o.shard_count = sn;
  o.dry_run = dry;
  o.progress = on_progress;
  o.cancel = cancel_cb;
  o.user = &b;
#ifdef HZ_WITH_MPI
  if (mpi_launched() && !dry && out) {
    int provided, size;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (size > 1) {
      o.jobs = 1;
      int rc = mpi_sweep(&sw, &o, out);
      hz_sweep_free(&sw);
      MPI_Finalize();
      return rc;
    }
    MPI_Finalize();
  }
#endif
  /* the sweep's names against the model first, so that a misspelt one is the only message */
  hz_dataset* probe = hz_dataset_open(&sw, &o, &err);
  if (!probe) return hz_sweep_free(&sw), hz_cli_fail(&err);
  hz_dataset_cases(probe, &b.inshard);
  hz_dataset_close(probe);
  fprintf(stderr, "hertz sweep: %ld cases (%ld in this shard), %d axes; checking them...\n",
          sw.ncase, b.inshard, sw.naxis);
  hz_dataset_report rep;
  int rc = hz_dataset_run(&sw, &o, &rep, &err);
  double run_s = b.started ? now() - b.t0 : 0; /* the cases, without the validation */
  if (b.on) fputc('\n', stderr);
  if (rep.cancelled) {
    fprintf(stderr,
            "hertz sweep: interrupted after %ld of %ld cases; run the same command to resume\n",
            rep.done, rep.ncase - rep.skipped);
    hz_sweep_free(&sw);
    return 130;
  }
  if (rc && !b.started) { /* a bad sweep, an impossible case, an unwritable folder: nothing ran */
    hz_sweep_free(&sw);
    return hz_cli_fail(&err);
  }
  if (dry) {
    for (int a = 0; a < sw.naxis; a++) {
      printf("%s (%d):", sw.axis[a].name, sw.axis[a].n);
      for (int k = 0; k < sw.axis[a].n; k++) printf(" %s", sw.axis[a].values[k]);
      printf("\n");
    }
    printf("%ld cases, all valid\n", sw.ncase);
    hz_sweep_free(&sw);
    return 0;
  }
  char name[96];
  if (sn > 1)
    snprintf(name, sizeof name, "manifest.shard-%ld-of-%ld.csv", si, sn);
  else
    snprintf(name, sizeof name, "manifest.csv");
  printf("hertz sweep: %ld cases run in %.1f s (%.1f cases/min), %ld failed, %ld skipped; %s/%s\n",
         rep.done, run_s, run_s > 0 ? 60.0 * rep.done / run_s : 0.0, rep.failed,
         rep.skipped, out, rc ? "(incomplete)" : name);
  rc = rc ? hz_cli_fail(&err) : rep.failed ? 2 : 0;
  if (rep.failed)
    fprintf(stderr, "hertz sweep: %ld cases failed: their errors are in the manifest\n",
            rep.failed);
  hz_sweep_free(&sw);
  return rc;
}
