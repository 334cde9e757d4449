/*
 * dataset.c — the dataset engine (hertz_dataset.h): a sweep bound to its model, every case
 * validated before anything is written, the cases run on a pool of threads (one hz_data each),
 * the measurement model (band limit, additive noise at an SNR), one HDF5 file and one record per
 * case, resume, and the manifest (manifest.c).
 *
 * Nothing is lost: files go to temporary names and are renamed when complete; a case with a
 * record is done, so an interrupted run resumes with the same call and re-runs only the
 * unfinished cases; a failing case records its error and the others go on.  Every case is
 * deterministic (its noise seeded by the case number), so the dataset is bit-identical whatever
 * the number of threads or shards.  Sizes come from the model and the sweep: no fixed arrays.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dataset_impl.h"
#include "hertz_analysis.h"
#include "hertz_io.h"
#include "hertz_measure.h"
#include "internal.h"

void hz_dataset_options_default(hz_dataset_options* o) {
  memset(o, 0, sizeof *o);
  o->shard_count = 1;
}

int hzd_cancelled(hz_dataset* ds) {
  if (atomic_load(&ds->stop)) return 1;
  if (ds->o.cancel && ds->o.cancel(ds->o.user)) {
    atomic_store(&ds->stop, 1);
    return 1;
  }
  return 0;
}

/* ---- binding a sweep to its model ----------------------------------------------------------- */

static int declared(const hz_dataset* ds, const char* name) {
  for (int p = 0; p < ds->nparam; p++)
    if (strcmp(ds->param[p], name) == 0) return 1;
  return 0;
}

void hz_dataset_close(hz_dataset* ds) {
  if (!ds) return;
  for (int i = 0; i < ds->nparam; i++)
    free(ds->param[i]), free(ds->column[i]), free(ds->pdefault[i]);
  free(ds->param);
  free(ds->is_label);
  free(ds->column), free(ds->ptype), free(ds->selector), free(ds->pdefault);
  for (int i = 0; i < ds->nid; i++) free(ds->id_key[i]), free(ds->id_val[i]);
  free(ds->id_key), free(ds->id_val);
  free(ds->cases);
  free(ds->dir);
  pthread_mutex_destroy(&ds->lock);
  free(ds);
}

hz_dataset* hz_dataset_open(const hz_sweep* sw, const hz_dataset_options* o, hz_error* err) {
  hz_dataset* ds = calloc(1, sizeof *ds);
  if (!ds) return hzu_error(err, HZ_ERR_MEMORY, "out of memory"), NULL;
  pthread_mutex_init(&ds->lock, NULL);
  atomic_init(&ds->stop, 0);
  ds->sw = sw;
  if (o)
    ds->o = *o;
  else
    hz_dataset_options_default(&ds->o);
  if (ds->o.shard_count < 1) ds->o.shard_count = 1;
  ds->first_bad = -1;
  if (ds->o.shard_count > 1 && (ds->o.shard_index < 0 || ds->o.shard_index >= ds->o.shard_count)) {
    hzu_error(err, HZ_ERR_INPUT, "shard %ld of %ld: the index must be in 0..%ld", ds->o.shard_index,
              ds->o.shard_count, ds->o.shard_count - 1);
    return hz_dataset_close(ds), NULL;
  }
  if (ds->o.out_dir && !(ds->dir = hzu_strdup(ds->o.out_dir))) {
    hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    return hz_dataset_close(ds), NULL;
  }
  /* the declared parameters, from the model at its defaults */
  hz_error e2 = {0};
  hz_spec* spec = hz_load_lua(sw->model, NULL, 0, &e2);
  if (!spec) {
    hzu_error(err, e2.code, "%s: model: %s", sw->path, e2.msg);
    return hz_dataset_close(ds), NULL;
  }
  int np = spec->nparam;
  ds->param = calloc((size_t)(np ? np : 1), sizeof *ds->param);
  ds->is_label = calloc((size_t)(np ? np : 1), sizeof *ds->is_label);
  ds->column = calloc((size_t)(np ? np : 1), sizeof *ds->column);
  ds->ptype = calloc((size_t)(np ? np : 1), sizeof *ds->ptype);
  ds->selector = calloc((size_t)(np ? np : 1), sizeof *ds->selector);
  ds->pdefault = calloc((size_t)(np ? np : 1), sizeof *ds->pdefault);
  int oom =
      !ds->param || !ds->is_label || !ds->column || !ds->ptype || !ds->selector || !ds->pdefault;
  for (int i = 0; !oom && i < np; i++) {
    const hz_model_param* sp = &spec->param[i];
    const char* nm = sp->name;
    ds->param[i] = hzu_strdup(nm);
    ds->column[i] = hzd_column(nm);
    ds->pdefault[i] = hzu_strdup(sp->value ? sp->value : "");
    ds->nparam++;
    if (!ds->param[i] || !ds->column[i] || !ds->pdefault[i]) {
      oom = 1;
      break;
    }
    ds->ptype[i] = (int)sp->type;
    ds->selector[i] = sp->type == HZ_PARAM_STRING && sp->choices &&
                      hzu_choice_index(sp->choices, "none") >= 0;
    if (sw->nlabel) {
      for (int l = 0; l < sw->nlabel; l++) ds->is_label[i] |= strcmp(sw->label[l], nm) == 0;
    } else {
      ds->is_label[i] = strstr(nm, "defect") || strstr(nm, "spall") || strstr(nm, "fault");
    }
  }
  if (oom) {
    hz_spec_free(spec);
    hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    return hz_dataset_close(ds), NULL;
  }
  int idrc = hzd_identity_build(ds, spec, err);
  hz_spec_free(spec);
  if (idrc) return hz_dataset_close(ds), NULL;
  /* every column of the manifest has one name: a parameter stored as param.NAME must not meet
   * another parameter declared under that very name */
  int bad = 0;
  for (int i = 0; !bad && i < ds->nparam; i++) {
    if (strcmp(ds->column[i], ds->param[i]) == 0) continue; /* stored under its own name */
    for (int j = 0; !bad && j < ds->nparam; j++)
      if (strcmp(ds->column[i], ds->param[j]) == 0)
        bad = hzu_error(err, HZ_ERR_INPUT,
                        "%s: model: parameter '%s' is stored as '%s' in the dataset ('%s' is one "
                        "of the dataset's own columns), and the model also declares a parameter "
                        "'%s': rename one of them",
                        sw->path, ds->param[i], ds->column[i], ds->param[i], ds->param[j]);
  }
  if (bad) return hz_dataset_close(ds), NULL;
  /* every name in the sweep is a declared parameter */
  char* known = NULL;
  for (int i = 0; !bad && i < sw->nset; i++)
    if (!declared(ds, sw->set_name[i])) {
      known = hzu_name_list((const char* const*)ds->param, ds->nparam);
      bad = hzu_error(err, HZ_ERR_INPUT,
                      "%s:%d: set: the model declares no parameter '%s' (it has: %s)", sw->path,
                      sw->set_line[i], sw->set_name[i], known ? known : "?");
    }
  for (int a = 0; !bad && a < sw->naxis; a++)
    if (!declared(ds, sw->axis[a].name)) {
      known = hzu_name_list((const char* const*)ds->param, ds->nparam);
      bad = hzu_error(err, HZ_ERR_INPUT,
                      "%s:%d:%d: axes: the model declares no parameter '%s' (it has: %s)", sw->path,
                      sw->axis[a].line, sw->axis[a].col, sw->axis[a].name, known ? known : "?");
    }
  for (int l = 0; !bad && l < sw->nlabel; l++)
    if (!declared(ds, sw->label[l]))
      bad = hzu_error(err, HZ_ERR_INPUT, "%s: labels: the model declares no parameter '%s'",
                      sw->path, sw->label[l]);
  free(known);
  if (bad) return hz_dataset_close(ds), NULL;
  /* the shard's cases */
  ds->cases = malloc((size_t)(sw->ncase ? sw->ncase : 1) * sizeof *ds->cases);
  if (!ds->cases) {
    hzu_error(err, HZ_ERR_MEMORY, "%s: out of memory for %ld cases", sw->path, sw->ncase);
    return hz_dataset_close(ds), NULL;
  }
  for (long k = 0; k < sw->ncase; k++)
    if (ds->o.shard_count <= 1 || k % ds->o.shard_count == ds->o.shard_index)
      ds->cases[ds->ncases++] = k;
  return ds;
}

const long* hz_dataset_cases(const hz_dataset* ds, long* n) {
  *n = ds->ncases;
  return ds->cases;
}

/* ---- one case ------------------------------------------------------------------------------- */

static const char* value_of(const hz_override* ov, int n, const hz_model* m, const char* name) {
  for (int i = n - 1; i >= 0; i--)
    if (strcmp(ov[i].name, name) == 0) return ov[i].value;
  for (int i = 0; m && i < m->nparam; i++)
    if (strcmp(m->param[i].name, name) == 0) return m->param[i].value;
  return "";
}

/* healthy / outer / inner+spall: the active label parameters (fault selectors not "none", true
 * booleans), joined with '+'.  The label comes from the case's parameters, not from its run: a
 * case whose solver fails keeps its true label.  The values are the compiled model's when the
 * case compiled (its canonical text), else the case's overrides over the declared defaults. */
static void fault_label(const hz_dataset* ds, const hz_model* m, const hz_override* ov, int nov,
                        hzd_buf* out) {
  for (int i = 0; i < ds->nparam; i++) {
    if (!ds->is_label[i]) continue;
    const char* v = NULL;
    for (int j = 0; m && !v && j < m->nparam; j++)
      if (strcmp(m->param[j].name, ds->param[i]) == 0) v = m->param[j].value;
    for (int j = nov - 1; !m && !v && j >= 0; j--)
      if (strcmp(ov[j].name, ds->param[i]) == 0) v = ov[j].value;
    if (!v) v = ds->pdefault[i];
    const char* add = NULL;
    /* a fault selector: a choice that can be "none" (defect = none|outer|inner|ball) */
    if (ds->selector[i] && strcmp(v, "none") != 0) add = v;
    if (ds->ptype[i] == HZ_PARAM_BOOL && strcmp(v, "true") == 0) add = ds->param[i];
    if (!add) continue;
    if (out->len) hzd_puts(out, "+");
    hzd_puts(out, add);
  }
  if (!out->len) hzd_puts(out, "healthy");
}

typedef struct collect {
  hz_dataset* ds;
  long n, cap;
  int nsel;
  const int* sel; /* channels kept */
  double* t;
  double* v;
  int oom;
} collect;

static int collect_sample(void* user, double t, const double* chan, int nchan) {
  collect* c = user;
  (void)nchan;
  if (hzd_cancelled(c->ds)) return 1;
  if (c->n == c->cap) {
    long cap = c->cap ? 2 * c->cap : 8192;
    double* nt = realloc(c->t, (size_t)cap * sizeof *nt);
    if (nt) c->t = nt;
    double* nv =
        nt ? realloc(c->v, (size_t)cap * (size_t)(c->nsel ? c->nsel : 1) * sizeof *nv) : NULL;
    if (nv) c->v = nv;
    if (!nt || !nv) return c->oom = 1;
    c->cap = cap;
  }
  c->t[c->n] = t;
  for (int k = 0; k < c->nsel; k++) c->v[c->n * c->nsel + k] = chan[c->sel[k]];
  c->n++;
  return 0;
}

/* The channels to store, as indices into the model's (malloc'ed, *nsel of them). */
static int select_channels(const hz_sweep* sw, const hz_model* m, int** sel, int* nsel,
                           hz_error* err) {
  int n = sw->nchan ? sw->nchan : m->nchan;
  *sel = malloc((size_t)(n ? n : 1) * sizeof **sel);
  *nsel = 0;
  if (!*sel) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  if (!sw->nchan) {
    for (int k = 0; k < m->nchan; k++) (*sel)[k] = k;
    *nsel = m->nchan;
    return 0;
  }
  for (int i = 0; i < sw->nchan; i++) {
    int s = -1;
    for (int k = 0; k < m->nchan; k++)
      if (strcmp(m->chan_name[k], sw->chan[i]) == 0) s = k;
    if (s < 0) {
      char* known = hzu_name_list((const char* const*)m->chan_name, m->nchan);
      hzu_error(err, HZ_ERR_INPUT,
                "%s:%d: sim.channels: the model has no channel '%s' (it has: %s)", sw->path,
                sw->chan_line, sw->chan[i], known ? known : "?");
      free(known);
      free(*sel);
      *sel = NULL;
      return HZ_ERR_INPUT;
    }
    (*sel)[i] = s;
  }
  *nsel = sw->nchan;
  return 0;
}

/* The overrides of case k (malloc'ed: the fixed set and one per axis), and a model's `seed`
 * (its random slip, physics.md 12.1) when the sweep does not fix it: each case its own, drawn
 * from the sweep's seed and the case number, so the dataset is the same whatever the workers. */
static hz_override* case_overrides(const hz_dataset* ds, long k, int* n, hz_error* err) {
  const hz_sweep* sw = ds->sw;
  hz_override* ov = malloc((size_t)(sw->nset + sw->naxis + 2) * sizeof *ov);
  if (!ov) return hzu_error(err, HZ_ERR_MEMORY, "out of memory"), NULL;
  *n = hz_sweep_case(sw, k, ov);
  static _Thread_local char seed[24]; /* read by hz_load_lua before the next case on this thread */
  int has = 0, given = 0;
  for (int i = 0; i < ds->nparam; i++) has |= strcmp(ds->param[i], "seed") == 0;
  for (int i = 0; i < *n; i++) given |= strcmp(ov[i].name, "seed") == 0;
  if (has && !given) {
    snprintf(seed, sizeof seed, "%llu", (unsigned long long)(hz_rng_seed(sw->seed, "seed", (uint64_t)k) >> 34));
    ov[(*n)++] = (hz_override){"seed", seed};
  }
  return ov;
}

static hz_model* compile_case(const hz_dataset* ds, const hz_override* ov, int nov, hz_error* err) {
  hz_spec* spec = hz_load_lua(ds->sw->model, ov, nov, err);
  hz_model* m = spec ? hz_compile(spec, err) : NULL;
  hz_spec_free(spec);
  return m;
}

/* measurement (in place): band limit, noise relative to the signal and absolute, ADC
 * (hertz_measure.h, physics.md 12.6); the model's own noise floor applies to its `sensor`
 * channel when the sweep gives no noise */
static int measure(const hz_sweep* sw, const hz_model* m, const int* sel, long k, double fs, collect* c,
                   hz_error* err) {
  double* x = malloc((size_t)(c->n ? c->n : 1) * sizeof *x);
  if (!x) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  hz_measure me;
  hz_sweep_measure(sw, &me);
  double floor_rms = sw->noise || sw->noise_rms > 0 ? 0.0 : hz_measure_model_noise(m);
  int rc = 0;
  for (int ch = 0; ch < c->nsel && !rc; ch++) {
    for (long i = 0; i < c->n; i++) x[i] = c->v[i * c->nsel + ch];
    uint64_t g = hz_rng_seed(sw->noise_seed, m->chan_name[sel[ch]], (uint64_t)k);
    if (floor_rms > 0) me.noise_rms = strcmp(m->chan_name[sel[ch]], "sensor") == 0 ? floor_rms : 0.0;
    rc = hz_measure_apply(&me, x, c->n, fs, g, err);
    for (long i = 0; i < c->n; i++) c->v[i * c->nsel + ch] = x[i];
  }
  free(x);
  return rc;
}

static int write_h5(const hz_dataset* ds, const hz_model* m, const int* sel, int nsel, long k,
                    const char* fault, const hz_options* o, const collect* c, const char* path,
                    hz_error* err) {
  const hz_sweep* sw = ds->sw;
  const char** names = malloc((size_t)(nsel ? nsel : 1) * sizeof *names);
  const char** units = malloc((size_t)(nsel ? nsel : 1) * sizeof *units);
  hz_attr* at = malloc((size_t)(10 + m->nparam) * sizeof *at);
  char** key = calloc((size_t)(m->nparam ? m->nparam : 1), sizeof *key);
  int rc = 0;
  for (int i = 0; key && i < m->nparam; i++)
    if (!(key[i] = hzd_column(m->param[i].name))) rc = 1;
  if (rc || !names || !units || !at || !key) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  } else {
    for (int ch = 0; ch < nsel; ch++)
      names[ch] = m->chan_name[sel[ch]], units[ch] = m->chan_unit[sel[ch]];
    int na = 0;
    at[na++] = (hz_attr){"case", NULL, (double)k};
    at[na++] = (hz_attr){"fault", fault, 0};
    at[na++] = (hz_attr){"model", m->name, 0};
    at[na++] = (hz_attr){"hertz", HZ_VERSION, 0};
    at[na++] = (hz_attr){"fs", NULL, o->fs};
    at[na++] = (hz_attr){"t_start", NULL, o->settle};
    at[na++] = (hz_attr){"rtol", NULL, o->rtol};
    if (sw->noise) at[na++] = (hz_attr){"snr_db", NULL, sw->snr_db};
    if (sw->noise_rms > 0) at[na++] = (hz_attr){"measurement_noise_rms", NULL, sw->noise_rms};
    if (sw->adc_bits > 0) at[na++] = (hz_attr){"measurement_adc_bits", NULL, sw->adc_bits};
    for (int i = 0; i < m->nparam; i++) {
      const hz_model_param* p = &m->param[i];
      at[na++] = p->type == HZ_PARAM_NUMBER ? (hz_attr){key[i], NULL, strtod(p->value, NULL)}
                                            : (hz_attr){key[i], p->value, 0};
    }
    rc = hz_h5_write(path, nsel, names, units, c->n, c->t, c->v, at, na, err);
  }
  for (int i = 0; key && i < m->nparam; i++) free(key[i]);
  free(names), free(units), free(at), free(key);
  return rc;
}

int hz_dataset_run_case(hz_dataset* ds, long k) {
  const hz_sweep* sw = ds->sw;
  hz_error err = {0};
  double w0 = hzu_wall_seconds();
  char file[64];
  snprintf(file, sizeof file, "case_%06ld.h5", k);
  char* path = hzu_printf("%s/%s", ds->dir, file);
  char* rec = hzd_case_file(ds, k, "rec");
  int nov = 0, nsel = -1;
  int* sel = NULL;
  hz_override* ov = case_overrides(ds, k, &nov, &err);
  hz_model* m = ov ? compile_case(ds, ov, nov, &err) : NULL;
  hz_data* d = m ? hz_data_new(m, &err) : NULL;
  collect c = {.ds = ds};
  int rc = (!path || !rec || !d || select_channels(sw, m, &sel, &nsel, &err)) ? 1 : 0;
  if (!path || !rec) hzu_error(&err, HZ_ERR_MEMORY, "out of memory");
  hz_options o;
  if (!rc) {
    hz_options_default(&o, m);
    if (sw->settle > 0) o.settle = sw->settle;
    if (sw->duration > 0) o.t_end = sw->duration;
    if (sw->fs > 0) o.fs = sw->fs;
    if (sw->rtol > 0) o.rtol = sw->rtol;
    if (sw->solver >= 0) o.solver = (hz_solver)sw->solver;
    if (sw->linsol >= 0) o.linsol = (hz_linsol)sw->linsol;
    c.nsel = nsel;
    c.sel = sel;
    rc = hz_run(m, d, &o, collect_sample, &c, &err);
    if (rc &&
        atomic_load(&ds->stop)) { /* interrupted: leave no trace, the case re-runs on resume */
      free(c.t), free(c.v), free(sel), free(ov), free(path), free(rec);
      hz_data_free(d), hz_model_free(m);
      return HZ_ERR_CANCELLED;
    }
    if (rc && c.oom) {
      err.code = 0;
      hzu_error(&err, HZ_ERR_MEMORY, "out of memory after %ld samples", c.n);
    }
  }
  hzd_buf fault = {0};
  fault_label(ds, m, ov, ov ? nov : 0, &fault); /* whether or not the case ran */
  if (!rc) {
    rc = measure(sw, m, sel, k, o.fs, &c, &err);
    if (!rc && fault.oom) rc = hzu_error(&err, HZ_ERR_MEMORY, "out of memory");
    if (!rc) rc = write_h5(ds, m, sel, nsel, k, fault.s, &o, &c, path, &err);
  }
  /* the record: the manifest row, then the wall time */
  hzd_buf row = {0};
  hzd_printf(&row, "%ld,%s,%s,", k, rc ? "" : file, rc ? "failed" : "ok");
  hzd_csv(&row, fault.len ? fault.s : "healthy");
  for (int i = 0; i < ds->nparam; i++) {
    hzd_puts(&row, ",");
    hzd_csv(&row, value_of(ov, ov ? nov : 0, m, ds->param[i]));
  }
  const hz_stats* st = d ? hz_data_stats(d) : NULL;
  hzd_printf(&row, ",%ld,%ld,%ld,%ld,%ld,%ld,%ld,", rc ? 0 : c.n, st ? st->steps : 0,
             st ? st->rhs_evals : 0, st ? st->jac_evals : 0, st ? st->err_test_fails : 0,
             st ? st->nonlin_conv_fails : 0, st ? st->recoveries : 0);
  hzd_csv(&row, rc ? err.msg : "");
  hzd_printf(&row, "\n%ld,%.6f\n", k, hzu_wall_seconds() - w0);
  if (rec && !row.oom) hz_write_file_atomic(rec, row.s, row.len, NULL);
  free(row.s), free(fault.s);
  free(c.t), free(c.v), free(sel), free(ov), free(path), free(rec);
  hz_data_free(d);
  hz_model_free(m);
  return rc ? 1 : 0;
}

/* ---- the pool ------------------------------------------------------------------------------- */

static void validate_case(hz_dataset* ds, long k) {
  hz_error err = {0};
  int nov, nsel;
  int* sel = NULL;
  hz_override* ov = case_overrides(ds, k, &nov, &err);
  hz_model* m = ov ? compile_case(ds, ov, nov, &err) : NULL;
  int bad = !m || select_channels(ds->sw, m, &sel, &nsel, &err);
  free(sel), free(ov);
  hz_model_free(m);
  if (!bad) return;
  pthread_mutex_lock(&ds->lock);
  if (ds->first_bad < 0 || k < ds->first_bad) ds->first_bad = k, ds->first_err = err;
  pthread_mutex_unlock(&ds->lock);
}

static void* worker(void* arg) {
  hz_dataset* ds = arg;
  for (;;) {
    pthread_mutex_lock(&ds->lock);
    long i = ds->next++;
    pthread_mutex_unlock(&ds->lock);
    if (i >= ds->nqueue || hzd_cancelled(ds)) return NULL;
    long k = ds->queue[i];
    if (ds->validate_only) {
      validate_case(ds, k);
      continue;
    }
    int r = hz_dataset_run_case(ds, k);
    if (r == HZ_ERR_CANCELLED) continue;
    pthread_mutex_lock(&ds->lock);
    ds->done++;
    ds->failed += r != 0;
    if (ds->o.progress) ds->o.progress(ds->o.user, ds->done, ds->nqueue, ds->failed);
    pthread_mutex_unlock(&ds->lock);
  }
}

/* The queue on min(jobs, queue) threads; the calling thread works when none can start. */
static void run_pool(hz_dataset* ds, const long* queue, long n) {
  ds->queue = queue;
  ds->nqueue = n;
  ds->next = 0;
  long jobs = ds->o.jobs > 0 ? ds->o.jobs : sysconf(_SC_NPROCESSORS_ONLN);
  if (jobs < 1) jobs = 1;
  if (jobs > n) jobs = n;
  pthread_t* th = jobs > 0 ? malloc((size_t)jobs * sizeof *th) : NULL;
  long started = 0;
  while (th && started < jobs && pthread_create(&th[started], NULL, worker, ds) == 0) started++;
  if (!started) worker(ds);
  for (long t = 0; t < started; t++) pthread_join(th[t], NULL);
  free(th);
}

int hz_dataset_validate(hz_dataset* ds, hz_error* err) {
  ds->validate_only = 1;
  ds->first_bad = -1;
  run_pool(ds, ds->cases, ds->ncases);
  ds->validate_only = 0;
  if (atomic_load(&ds->stop))
    return hzu_error(err, HZ_ERR_CANCELLED, "%s: cancelled", ds->sw->path);
  if (ds->first_bad < 0) return 0;
  /* name the case by its axis values */
  hz_error e2 = {0};
  int n = 0;
  hz_override* ov = case_overrides(ds, ds->first_bad, &n, &e2);
  hzd_buf vals = {0};
  for (int i = ds->sw->nset; ov && i < ds->sw->nset + ds->sw->naxis && i < n; i++) /* the axes */
    hzd_printf(&vals, "%s%s=%s", i > ds->sw->nset ? ", " : "", ov[i].name, ov[i].value);
  int rc = hzu_error(err, HZ_ERR_INPUT, "%s: case %ld (%s) is impossible: %s", ds->sw->path,
                     ds->first_bad, vals.s ? vals.s : "", ds->first_err.msg);
  free(vals.s), free(ov);
  return rc;
}

/* ---- the whole run -------------------------------------------------------------------------- */

int hz_dataset_run(const hz_sweep* s, const hz_dataset_options* o, hz_dataset_report* rep,
                   hz_error* err) {
  double w0 = hzu_wall_seconds();
  hz_dataset_report r;
  memset(&r, 0, sizeof r);
  hz_dataset* ds = NULL;
  int rc = 0;
  if (!o || (!o->out_dir && !o->dry_run))
    rc = hzu_error(err, HZ_ERR_INPUT, "the dataset needs an output folder");
  if (!rc && !(ds = hz_dataset_open(s, o, err))) rc = err && err->code ? err->code : HZ_ERR_INPUT;
  if (!rc) {
    r.ncase = ds->ncases;
    rc = hz_dataset_validate(ds, err);
  }
  if (!rc && !o->dry_run) rc = hz_dataset_prepare(ds, err);
  if (!rc && !o->dry_run) {
    long* todo = malloc((size_t)(ds->ncases ? ds->ncases : 1) * sizeof *todo);
    if (!todo) rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    long ntodo = 0;
    for (long i = 0; todo && i < ds->ncases; i++) { /* resume: cases with a record are done */
      if (hz_dataset_case_finished(ds, ds->cases[i]))
        r.skipped++;
      else
        todo[ntodo++] = ds->cases[i];
    }
    if (todo) {
      if (ds->o.progress) ds->o.progress(ds->o.user, 0, ntodo, 0); /* the start: what will run */
      run_pool(ds, todo, ntodo);
      r.done = ds->done;
      r.failed = ds->failed;
      free(todo);
      if (atomic_load(&ds->stop)) {
        r.cancelled = 1;
        rc = hzu_error(err, HZ_ERR_CANCELLED,
                       "%s: cancelled after %ld of %ld cases; run again to resume", ds->dir, r.done,
                       ntodo);
      } else {
        long missing = hz_dataset_write_manifest(ds, ds->o.shard_index, ds->o.shard_count, err);
        if (missing < 0)
          rc = err && err->code ? err->code : HZ_ERR_IO;
        else if (missing)
          rc = HZ_ERR_INPUT;
      }
    }
  }
  if (ds && atomic_load(&ds->stop)) r.cancelled = 1;
  hz_dataset_close(ds);
  r.wall_s = hzu_wall_seconds() - w0;
  if (rep) *rep = r;
  return rc;
}

int hz_dataset_merge(const char* out_dir, hz_error* err) {
  char* sp = hzu_printf("%s/sweep.yaml", out_dir);
  char* dp = hzu_printf("%s/dataset.yaml", out_dir);
  if (!sp || !dp) return free(sp), free(dp), hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  /* the model as resolved when the dataset was made */
  char* model = NULL;
  FILE* f = fopen(dp, "r");
  char* line = NULL;
  size_t cap = 0;
  ssize_t n;
  while (f && !model && (n = getline(&line, &cap, f)) > 0)
    if (strncmp(line, "model: ", 7) == 0) {
      line[strcspn(line, "\n")] = 0;
      model = hzu_strdup(line + 7);
    }
  free(line);
  if (f) fclose(f);
  hz_sweep sw;
  int rc = hz_sweep_load(sp, &sw, err);
  if (!rc && model && *model) {
    free(sw.model);
    sw.model = model;
    model = NULL;
  }
  free(model);
  if (!rc) {
    hz_dataset_options o;
    hz_dataset_options_default(&o);
    o.out_dir = out_dir;
    hz_dataset* ds = hz_dataset_open(&sw, &o, err);
    if (!ds) rc = err && err->code ? err->code : HZ_ERR_INPUT;
    /* the records are those of the sweep and model the folder names (not one edited since) */
    if (ds && hzd_identity_check(ds, dp, 1, err) > 0) {
      rc = err && err->code ? err->code : HZ_ERR_INPUT;
      hz_dataset_close(ds);
      ds = NULL;
    }
    long missing = ds ? hz_dataset_write_manifest(ds, 0, 1, err) : 0;
    if (ds && missing) rc = missing < 0 ? (err && err->code ? err->code : HZ_ERR_IO) : HZ_ERR_INPUT;
    hz_dataset_close(ds);
    hz_sweep_free(&sw);
  }
  free(sp), free(dp);
  return rc;
}
