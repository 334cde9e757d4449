/*
 * hertz_dataset.h — generate a labelled dataset from a sweep, from C (or Python), without the CLI.
 *
 *   hz_sweep sw;
 *   hz_error err = {0};
 *   if (hz_sweep_load("models/sweeps/paper_faults.yaml", &sw, &err)) fail(err.msg);
 *   hz_dataset_options o;
 *   hz_dataset_options_default(&o);
 *   o.out_dir = "data/pf";
 *   o.jobs = 4;
 *   hz_dataset_report rep;
 *   int rc = hz_dataset_run(&sw, &o, &rep, &err);
 *   hz_sweep_free(&sw);
 *
 * A dataset folder holds one HDF5 file per case (`case_NNNNNN.h5`: the channels, the labels and every
 * model parameter as attributes), `manifest.csv` (a row per case: id, file, status, fault label, the
 * swept and fixed parameters, sample count, solver statistics, error message) and `timings.csv`.
 * Every case is validated before anything is written.  Each finished case leaves a record in the
 * folder, so a run that is interrupted (cancel callback, a signal, a crash) resumes where it stopped
 * when called again with the same sweep and folder.  The output is bit-identical whatever the number
 * of jobs, the sharding or the resumptions.
 *
 * This is the engine behind `hertz sweep`; the CLI adds only argument parsing, the progress bar and
 * MPI distribution.
 */
#ifndef HERTZ_DATASET_H
#define HERTZ_DATASET_H

#include "hertz.h"
#include "hertz_sweep.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Called after every finished case (from a worker thread, one call at a time), and once with
 * done = 0 before the first case runs, once every case validated and the folder is ready
 * (from the calling thread): `total` is what this call will run, the shard's cases less those
 * finished by an earlier run. */
typedef void (*hz_dataset_progress_fn)(void* user, long done, long total, long failed);
/* Polled before each case and from the running integrations: nonzero stops the run.  Finished
 * cases stay; the interrupted ones leave no trace and run again on resume.  It is polled from
 * every worker thread, at every output sample: keep it cheap and thread-safe (read a flag). */
typedef int (*hz_dataset_cancel_fn)(void* user);

/* hz_dataset_run's status when the cancel callback stopped it (report.cancelled is set). */
#define HZ_ERR_CANCELLED 5

typedef struct hz_dataset_options {
  const char* out_dir;             /* the dataset folder (created if missing) */
  int jobs;                        /* worker threads; <= 0: every core */
  long shard_index, shard_count;   /* run the cases with id % count == index; count <= 1: all */
  int dry_run;                     /* validate every case and write nothing */
  hz_dataset_progress_fn progress; /* NULL: none */
  hz_dataset_cancel_fn cancel;     /* NULL: never */
  void* user;                      /* passed to both callbacks */
} hz_dataset_options;

typedef struct hz_dataset_report {
  long ncase;    /* cases in the sweep (in this shard) */
  long skipped;  /* already finished by an earlier run */
  long done;     /* finished in this call, failed ones included */
  long failed;   /* cases whose model or integration failed (recorded in the manifest) */
  int cancelled; /* nonzero when the cancel callback stopped the run */
  double wall_s; /* wall-clock time of this call */
} hz_dataset_report;

void hz_dataset_options_default(hz_dataset_options* o);

/* Runs (or, with dry_run, validates) every case of the sweep into o->out_dir.  Returns HZ_OK when
 * every case finished (failed cases are recorded, not an error), or an error status with err->msg
 * (bad sweep, a case that does not validate, an unwritable folder, cancelled). */
int hz_dataset_run(const hz_sweep* s, const hz_dataset_options* o, hz_dataset_report* rep,
                   hz_error* err);

/* Writes manifest.csv and timings.csv of a folder whose cases were run in shards. */
int hz_dataset_merge(const char* out_dir, hz_error* err);

/* A sweep given as text (YAML, or JSON, which is YAML's flow style), as if read from a file whose
 * folder is base_dir (the model path is resolved against it).  `name` appears in error messages in
 * place of a file name. */
int hz_sweep_load_text(const char* text, const char* name, const char* base_dir, hz_sweep* s,
                       hz_error* err);

/* ---- the steps of hz_dataset_run, for distributing cases yourself (MPI: `hertz sweep`) ------
 *
 * One hz_dataset per process: open it on every process, validate and prepare the folder once,
 * run each case once somewhere (any process, any order), then write the manifest once. */
typedef struct hz_dataset hz_dataset;

/* Binds the sweep to its model (every name in the sweep must be a declared parameter) and to
 * o->out_dir (may be NULL for validation only).  The sweep and the options must outlive it. */
hz_dataset* hz_dataset_open(const hz_sweep* s, const hz_dataset_options* o, hz_error* err);
void hz_dataset_close(hz_dataset* ds);
/* Compiles every case of the shard (o->jobs threads); an impossible case is an error naming the
 * case, its axis values and why. */
int hz_dataset_validate(hz_dataset* ds, hz_error* err);
/* Creates the folder with its copy of the sweep (sweep.yaml) and dataset.yaml (with the sweep's
 * identity), and removes the temporary files an interrupted run left.  A folder that holds
 * another sweep's dataset is refused (HZ_ERR_INPUT, naming what differs), so a resume never
 * mixes two sweeps. */
int hz_dataset_prepare(hz_dataset* ds, hz_error* err);
/* The case ids of the shard, in order (borrowed), and whether case k has its record. */
const long* hz_dataset_cases(const hz_dataset* ds, long* n);
int hz_dataset_case_finished(const hz_dataset* ds, long k);
/* Runs case k and leaves its HDF5 file and record: 0 ok, 1 failed (the record holds the error),
 * HZ_ERR_CANCELLED (no trace left). */
int hz_dataset_run_case(hz_dataset* ds, long k);
/* Writes manifest.csv and timings.csv (shard_count > 1: manifest.shard-I-of-N.csv and
 * timings.shard.csv) from the records.  Returns the count of cases without a record (nothing
 * written, err says which), or -1 with err filled when the files cannot be written. */
long hz_dataset_write_manifest(hz_dataset* ds, long shard_index, long shard_count, hz_error* err);

#ifdef __cplusplus
}
#endif
#endif
