/*
 * hertz_core.c — the CPython binding of the hertz C API (module hertz._core).
 *
 * A thin layer: every number comes from the engine (hz_load_lua, hz_compile, hz_run, the writers
 * of hertz_io.h, the dataset engine of hertz_dataset.h); this file only converts between C and
 * Python objects.  The pure-Python package (hertz/) gives it its user-facing shape.
 *
 * Threads.  An hz_model is immutable and shared; every run gets its own hz_data, so any number of
 * Python threads may run the same Model at once.  The GIL is released while loading, compiling
 * and integrating.
 *
 * Ctrl-C.  Python handles SIGINT only in the main thread, and only while that thread holds the
 * GIL.  So a blocking call made from the main thread runs the engine in a helper thread and waits
 * for it in slices of 50 ms, re-taking the GIL between slices to call PyErr_CheckSignals; a pending
 * KeyboardInterrupt sets a flag that the engine polls (the sample callback of hz_run, the cancel
 * callback of hz_dataset_run), the helper stops at its next poll, and the exception propagates.
 * Called from any other thread, the engine runs inline with the GIL released.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hertz.h"
#include "hertz_analysis.h"
#include "hertz_io.h"
#include "hertz_linear.h"
#include "hertz_dataset.h"
#include "hertz_sweep.h"

static PyObject* HertzError;   /* base class */
static PyObject* ModelError;   /* the model, a parameter or an option is wrong (HZ_ERR_INPUT) */
static PyObject* SolverError;  /* the integration failed (HZ_ERR_SOLVER) */
static PyObject* HertzIOError; /* a file could not be read or written (HZ_ERR_IO) */
static unsigned long main_thread_ident;

/* ---- errors --------------------------------------------------------------------------------- */

/* "path:line: ..." or "path:line:col: ..." -> file, line; else file = fallback, line = None */
static void split_location(const char* msg, const char* fallback, PyObject** file,
                           PyObject** line) {
  *file = NULL;
  *line = NULL;
  const char* c = strchr(msg, ':'); /* only the first field can be a file name */
  if (c && c > msg) {
    const char* d = c + 1;
    long ln = 0;
    int nd = 0;
    while (*d >= '0' && *d <= '9' && nd < 10) ln = ln * 10 + (*d++ - '0'), nd++;
    if (nd && *d == ':') {
      *file = PyUnicode_DecodeFSDefaultAndSize(msg, c - msg);
      *line = PyLong_FromLong(ln);
      if (*file && *line) return;
      Py_CLEAR(*file);
      Py_CLEAR(*line);
      PyErr_Clear();
    }
  }
  if (fallback) *file = PyUnicode_DecodeFSDefault(fallback);
  if (!*file) PyErr_Clear();
}

/* Raise the exception class matching err->code, with .code, .file and .line attributes. */
static PyObject* raise_hz(const hz_error* err, const char* fallback_file) {
  PyObject* cls = err->code == HZ_ERR_SOLVER   ? SolverError
                  : err->code == HZ_ERR_IO     ? HertzIOError
                  : err->code == HZ_ERR_MEMORY ? PyExc_MemoryError
                                               : ModelError;
  const char* msg = err->msg[0] ? err->msg : "unknown error";
  /* the message may quote bytes of a file name or of the input: never fail on them */
  PyObject* text = PyUnicode_DecodeUTF8(msg, (Py_ssize_t)strlen(msg), "replace");
  PyObject* exc = text ? PyObject_CallOneArg(cls, text) : NULL;
  Py_XDECREF(text);
  if (!exc) return NULL;
  if (cls != PyExc_MemoryError) {
    PyObject *file, *line;
    split_location(msg, fallback_file, &file, &line);
    PyObject* code = PyLong_FromLong(err->code ? err->code : HZ_ERR_INPUT);
    PyObject_SetAttrString(exc, "code", code);
    PyObject_SetAttrString(exc, "file", file ? file : Py_None);
    PyObject_SetAttrString(exc, "line", line ? line : Py_None);
    Py_XDECREF(code);
    Py_XDECREF(file);
    Py_XDECREF(line);
  }
  PyErr_SetObject(cls, exc);
  Py_DECREF(exc);
  return NULL;
}

/* ---- running engine work with Ctrl-C support ------------------------------------------------ */

typedef struct blocking {
  void (*fn)(void* arg);
  void* arg;
  atomic_int* cancel; /* set to 1 on KeyboardInterrupt */
  pthread_mutex_t lock;
  pthread_cond_t cond;
  int finished;
} blocking;

static void* blocking_main(void* p) {
  blocking* b = p;
  b->fn(b->arg);
  pthread_mutex_lock(&b->lock);
  b->finished = 1;
  pthread_cond_signal(&b->cond);
  pthread_mutex_unlock(&b->lock);
  return NULL;
}

/* Runs fn(arg) without the GIL.  Returns 0, or -1 with KeyboardInterrupt (or another exception
 * raised by a signal handler) set; fn has returned in both cases. */
static int run_blocking(void (*fn)(void*), void* arg, atomic_int* cancel) {
  if (PyThread_get_thread_ident() != main_thread_ident) {
    PyThreadState* ts = PyEval_SaveThread();
    fn(arg);
    PyEval_RestoreThread(ts);
    return 0;
  }
  blocking b;
  memset(&b, 0, sizeof b);
  b.fn = fn;
  b.arg = arg;
  b.cancel = cancel;
  pthread_mutex_init(&b.lock, NULL);
  pthread_cond_init(&b.cond, NULL);
  pthread_t th;
  if (pthread_create(&th, NULL, blocking_main, &b)) { /* no thread: run inline, uninterruptible */
    pthread_mutex_destroy(&b.lock);
    pthread_cond_destroy(&b.cond);
    PyThreadState* ts = PyEval_SaveThread();
    fn(arg);
    PyEval_RestoreThread(ts);
    return 0;
  }
  int interrupted = 0, finished = 0;
  while (!finished) {
    PyThreadState* ts = PyEval_SaveThread();
    pthread_mutex_lock(&b.lock);
    if (!b.finished) {
      struct timespec ts;
      clock_gettime(CLOCK_REALTIME, &ts);
      ts.tv_nsec += 50 * 1000 * 1000;
      if (ts.tv_nsec >= 1000000000L) ts.tv_sec++, ts.tv_nsec -= 1000000000L;
      pthread_cond_timedwait(&b.cond, &b.lock, &ts);
    }
    finished = b.finished;
    pthread_mutex_unlock(&b.lock);
    PyEval_RestoreThread(ts);
    if (!finished && !interrupted && PyErr_CheckSignals()) {
      interrupted = 1; /* keep the exception; wait for the engine to stop at its next poll */
      atomic_store(cancel, 1);
    }
  }
  pthread_join(th, NULL);
  pthread_mutex_destroy(&b.lock);
  pthread_cond_destroy(&b.cond);
  return interrupted ? -1 : 0;
}

/* ---- Model ---------------------------------------------------------------------------------- */

typedef struct {
  PyObject_HEAD hz_model* m;
} ModelObject;

static PyTypeObject ModelType;

typedef struct load_job {
  const char* path;
  hz_override* sets;
  int nset;
  hz_model* m;
  hz_error err;
} load_job;

static void do_load(void* p) {
  load_job* j = p;
  hz_spec* spec = hz_load_lua(j->path, j->sets, j->nset, &j->err);
  j->m = spec ? hz_compile(spec, &j->err) : NULL;
  hz_spec_free(spec);
}

/* _core.Model(path, sets): sets is a sequence of (name, value) string pairs, as --set takes them */
static int Model_init(ModelObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"path", "sets", NULL};
  PyObject* pathobj = NULL;
  PyObject* sets = NULL;
  if (self->m) { /* runs borrow the compiled model: it is never replaced */
    PyErr_SetString(PyExc_TypeError, "a Model is initialised once");
    return -1;
  }
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O&|O", kwlist, PyUnicode_FSConverter, &pathobj,
                                   &sets))
    return -1;
  PyObject* seq =
      sets ? PySequence_Fast(sets, "sets must be a sequence of (name, value) pairs") : NULL;
  if (sets && !seq) return Py_DECREF(pathobj), -1;
  Py_ssize_t n = seq ? PySequence_Fast_GET_SIZE(seq) : 0;
  load_job j;
  memset(&j, 0, sizeof j);
  j.path = PyBytes_AS_STRING(pathobj);
  j.sets = calloc((size_t)(n ? n : 1), sizeof *j.sets);
  PyObject** keep = calloc((size_t)(2 * n + 1), sizeof *keep);
  int rc = 0;
  if (!j.sets || !keep) {
    PyErr_NoMemory();
    rc = -1;
  }
  for (Py_ssize_t i = 0; i < n && !rc; i++) {
    PyObject* pair = PySequence_Fast_GET_ITEM(seq, i);
    PyObject *name, *value;
    if (!PyArg_ParseTuple(pair, "UU", &name, &value)) {
      rc = -1;
      break;
    }
    j.sets[i].name = PyUnicode_AsUTF8(name);
    j.sets[i].value = PyUnicode_AsUTF8(value);
    if (!j.sets[i].name || !j.sets[i].value) rc = -1;
    keep[2 * i] = name, keep[2 * i + 1] = value;
    Py_INCREF(name), Py_INCREF(value);
  }
  j.nset = (int)n;
  if (!rc) {
    PyThreadState* ts = PyEval_SaveThread();
    do_load(&j);
    PyEval_RestoreThread(ts);
    if (!j.m) {
      raise_hz(&j.err, j.path);
      rc = -1;
    }
  }
  for (Py_ssize_t i = 0; keep && i < 2 * n; i++) Py_XDECREF(keep[i]);
  free(keep);
  free(j.sets);
  Py_XDECREF(seq);
  Py_DECREF(pathobj);
  if (rc) return -1;
  self->m = j.m;
  return 0;
}

static void Model_dealloc(ModelObject* self) {
  hz_model_free(self->m);
  Py_TYPE(self)->tp_free((PyObject*)self);
}

static int model_ready(ModelObject* self) {
  if (self->m) return 1;
  PyErr_SetString(HertzError, "the model is not loaded");
  return 0;
}

static PyObject* str_or_none(const char* s) {
  if (!s) Py_RETURN_NONE;
  return PyUnicode_FromString(s);
}

/* list of (name, kind, mass, q0, v0, element) */
static PyObject* Model_dofs(ModelObject* self, PyObject* unused) {
  if (!model_ready(self)) return NULL;
  const hz_model* m = self->m;
  PyObject* out = PyList_New(m->ndof);
  for (int j = 0; out && j < m->ndof; j++) {
    PyObject* t = Py_BuildValue(
        "(ssdddN)", m->dof_name[j], m->dof_kind[j] == HZE_ANGLE ? "angle" : "displacement",
        m->dof_mass[j], m->q0[j], m->v0[j],
        str_or_none(m->dof_elem[j] >= 0 ? m->elem_name[m->dof_elem[j]] : NULL));
    if (!t) return Py_DECREF(out), NULL;
    PyList_SET_ITEM(out, j, t);
  }
  return out;
}

/* list of (name, unit, kind) */
static PyObject* Model_channels(ModelObject* self, PyObject* unused) {
  if (!model_ready(self)) return NULL;
  static const char* kinds[] = {"displacement", "velocity", "acceleration", "element", "energy"};
  const hz_model* m = self->m;
  PyObject* out = PyList_New(m->nchan);
  for (int k = 0; out && k < m->nchan; k++) {
    int kind = m->chan_kind[k] >= 0 && m->chan_kind[k] <= 4 ? m->chan_kind[k] : 3;
    PyObject* t = Py_BuildValue("(sss)", m->chan_name[k], m->chan_unit[k], kinds[kind]);
    if (!t) return Py_DECREF(out), NULL;
    PyList_SET_ITEM(out, k, t);
  }
  return out;
}

/* list of (name, type, type doc, source "file:line", [dof names], [(output, unit)]) */
static PyObject* Model_elements(ModelObject* self, PyObject* unused) {
  if (!model_ready(self)) return NULL;
  const hz_model* m = self->m;
  PyObject* out = PyList_New(m->nelem);
  for (int e = 0; out && e < m->nelem; e++) {
    PyObject* dofs = PyList_New(m->elem_locnum[e]);
    for (int a = 0; dofs && a < m->elem_locnum[e]; a++)
      PyList_SET_ITEM(dofs, a,
                      PyUnicode_FromString(m->dof_name[m->loc_dof[m->elem_locadr[e] + a]]));
    PyObject* outs = PyList_New(m->elem_outnum[e]);
    for (int o = 0; outs && o < m->elem_outnum[e]; o++) {
      int g = m->elem_outadr[e] + o;
      PyList_SET_ITEM(outs, o, Py_BuildValue("(ss)", m->out_name[g], m->out_unit[g]));
    }
    const hze_type* ty = m->elem_type[e];
    PyObject* t = (dofs && outs) ? Py_BuildValue("(sssNN)", m->elem_name[e], ty ? ty->name : "?",
                                                 m->elem_src[e] ? m->elem_src[e] : "", dofs, outs)
                                 : NULL;
    if (!t) return Py_XDECREF(dofs), Py_XDECREF(outs), Py_DECREF(out), NULL;
    PyList_SET_ITEM(out, e, t);
  }
  return out;
}

/* list of (name, type, value, default, unit, doc, choices, min, max, overridden) */
static PyObject* Model_params(ModelObject* self, PyObject* unused) {
  if (!model_ready(self)) return NULL;
  static const char* types[] = {"number", "string", "bool"};
  const hz_model* m = self->m;
  PyObject* out = PyList_New(m->nparam);
  for (int i = 0; out && i < m->nparam; i++) {
    const hz_model_param* p = &m->param[i];
    PyObject* t = Py_BuildValue("(sssssssNNO)", p->name, types[p->type], p->value, p->fallback,
                                p->unit ? p->unit : "", p->doc ? p->doc : "",
                                p->choices ? p->choices : "", PyFloat_FromDouble(p->min),
                                PyFloat_FromDouble(p->max), p->overridden ? Py_True : Py_False);
    if (!t) return Py_DECREF(out), NULL;
    PyList_SET_ITEM(out, i, t);
  }
  return out;
}

typedef struct meta_list {
  PyObject* list;
  int bad;
} meta_list;

static void meta_collect(void* user, const char* elem, const char* key, const char* text,
                         double value, const char* unit) {
  meta_list* ml = user;
  if (ml->bad) return;
  PyObject* t = text ? Py_BuildValue("(sssOs)", elem, key, text, Py_None, unit ? unit : "")
                     : Py_BuildValue("(ssOds)", elem, key, Py_None, value, unit ? unit : "");
  if (!t || PyList_Append(ml->list, t)) ml->bad = 1;
  Py_XDECREF(t);
}

/* element metadata at the model's initial speeds: list of (element, key, text|None, value|None,
 * unit) */
static PyObject* Model_metadata(ModelObject* self, PyObject* unused) {
  if (!model_ready(self)) return NULL;
  meta_list ml = {PyList_New(0), 0};
  if (!ml.list) return NULL;
  hz_model_metadata(self->m, NULL, meta_collect, &ml);
  if (ml.bad) return Py_DECREF(ml.list), NULL;
  return ml.list;
}

static PyObject* Model_info(ModelObject* self, PyObject* unused) {
  if (!model_ready(self)) return NULL;
  const hz_model* m = self->m;
  return Py_BuildValue("{s:s,s:s,s:i,s:i,s:i,s:i,s:i,s:d,s:d,s:d}", "name", m->name, "path",
                       m->path, "ndof", m->ndof, "nstate", m->nstate, "nelem", m->nelem, "ncon",
                       m->ncon, "nnz", m->nnz, "t_end", m->t_end, "settle", m->settle, "fs", m->fs);
}

/* ---- Run: one integration's result ------------------------------------------------------------
 */

typedef struct {
  PyObject_HEAD PyObject* model; /* the ModelObject: keeps the hz_model alive */
  hz_data* d;                    /* this run's data: statistics and mean velocities */
  hz_options o;
  hz_model sub; /* the model seen through the selected channels (writers) */
  char** sel_name;
  char** sel_unit;
  int* sel_kind;
  int* sel_index;
  int nsel;
  int* sel;       /* (nsel) model channel of each column */
  PyObject* t;    /* (n) */
  PyObject* data; /* (nsel, n) */
  long n;
} RunObject;

static PyTypeObject RunType;

typedef struct run_job {
  const hz_model* m;
  hz_data* d;
  const hz_options* o;
  const int* sel;
  int nsel;
  double* t;
  double* v; /* (nsel, n) channel-major */
  long n, cap;
  atomic_int cancel;
  int rc;
  hz_error err;
} run_job;

static int run_sample(void* user, double t, const double* chan, int nchan) {
  run_job* j = user;
  if (atomic_load_explicit(&j->cancel, memory_order_relaxed)) return 1;
  if (j->n >= j->cap) return 1; /* more samples than hz_sample_count announced */
  j->t[j->n] = t;
  for (int k = 0; k < j->nsel; k++)
    j->v[(size_t)k * (size_t)j->cap + (size_t)j->n] = chan[j->sel[k]];
  j->n++;
  (void)nchan;
  return 0;
}

static void do_run(void* p) {
  run_job* j = p;
  j->rc = hz_run(j->m, j->d, j->o, run_sample, j, &j->err);
}

static void Run_dealloc(RunObject* self) {
  hz_data_free(self->d);
  Py_XDECREF(self->t);
  Py_XDECREF(self->data);
  Py_XDECREF(self->model);
  free(self->sel_name);
  free(self->sel_unit);
  free(self->sel_kind);
  free(self->sel_index);
  free(self->sel);
  Py_TYPE(self)->tp_free((PyObject*)self);
}

/* "solver must be cvode, ida or erk, got 'x'": the names from the engine's tables */
static PyObject* option_error(const char* what, const char* names, const char* v) {
  hz_error e = {HZ_ERR_INPUT, ""};
  snprintf(e.msg, sizeof e.msg, "%s must be %s, got '%s'", what, names, v);
  return raise_hz(&e, NULL);
}

/* Model.run(t_end, settle, fs, rtol, solver, linsol, max_steps, atol, channels, fd_jacobian):
 * NaN (and None) means the default, as an absent flag does for the CLI; other values are
 * checked by hz_options_check, the engine's bounds with its messages. */
static PyObject* Model_run(ModelObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"t_end",     "settle", "fs",       "rtol",        "solver", "linsol",
                           "max_steps", "atol",   "channels", "fd_jacobian", NULL};
  double t_end = NAN, settle = NAN, fs = NAN, rtol = NAN; /* NaN: the default */
  const char* solver = NULL;
  const char* linsol = NULL;
  PyObject* max_steps = Py_None;
  PyObject* atol = Py_None;
  PyObject* channels = Py_None;
  int fd = 0;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|ddddzzOOOp", kwlist, &t_end, &settle, &fs, &rtol,
                                   &solver, &linsol, &max_steps, &atol, &channels, &fd))
    return NULL;
  if (!model_ready(self)) return NULL;
  const hz_model* m = self->m;
  hz_options o;
  hz_options_default(&o, m);
  if (!isnan(rtol)) o.rtol = rtol;
  if (!isnan(t_end)) o.t_end = t_end;
  if (!isnan(settle)) o.settle = settle;
  if (!isnan(fs)) o.fs = fs;
  if (max_steps != Py_None) { /* a whole number (the Python layer checked its type) */
    long v = PyLong_AsLong(max_steps);
    if (v == -1 && PyErr_Occurred()) return NULL;
    o.max_steps = v;
  }
  if (solver && hz_solver_from_name(solver, &o.solver))
    return option_error("solver", hz_solver_names(), solver);
  if (linsol && hz_linsol_from_name(linsol, &o.linsol))
    return option_error("linsol", hz_linsol_names(), linsol);
  o.fd_jacobian = fd;
  if (atol != Py_None) { /* a sequence of HZ_NKIND numbers, <= 0 for the default */
    PyObject* seq = PySequence_Fast(atol, "atol must be a sequence");
    if (!seq) return NULL;
    if (PySequence_Fast_GET_SIZE(seq) != HZ_NKIND) {
      Py_DECREF(seq);
      return PyErr_Format(PyExc_ValueError, "atol needs %d values", HZ_NKIND);
    }
    for (int k = 0; k < HZ_NKIND; k++) {
      o.atol[k] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, k));
      if (PyErr_Occurred()) return Py_DECREF(seq), NULL;
    }
    Py_DECREF(seq);
  }
  /* the engine's checks and limits (the sample limit, HERTZ_MAX_OUTPUT_MB) before the arrays
   * are allocated: hz_run makes the same check, with the same message, too late for them */
  hz_error oe = {0};
  if (hz_options_check(m, &o, &oe)) return raise_hz(&oe, NULL);
  RunObject* r = PyObject_New(RunObject, &RunType);
  if (!r) return NULL;
  /* PyObject_New does not zero the fields */
  memset((char*)r + sizeof(PyObject), 0, sizeof *r - sizeof(PyObject));
  Py_INCREF(self);
  r->model = (PyObject*)self;
  r->o = o;
  /* channel selection: indices into the model's channels */
  if (channels == Py_None) {
    r->nsel = m->nchan;
  } else {
    PyObject* seq = PySequence_Fast(channels, "channels must be a sequence of channel indices");
    if (!seq) return Py_DECREF(r), NULL;
    r->nsel = (int)PySequence_Fast_GET_SIZE(seq);
    r->sel = calloc((size_t)(r->nsel ? r->nsel : 1), sizeof *r->sel);
    for (int k = 0; r->sel && k < r->nsel; k++) {
      long c = PyLong_AsLong(PySequence_Fast_GET_ITEM(seq, k));
      if ((c == -1 && PyErr_Occurred()) || c < 0 || c >= m->nchan) {
        Py_DECREF(seq);
        if (!PyErr_Occurred()) PyErr_Format(PyExc_IndexError, "channel index %ld out of range", c);
        return Py_DECREF(r), NULL;
      }
      r->sel[k] = (int)c;
    }
    Py_DECREF(seq);
  }
  if (!r->sel) {
    r->sel = calloc((size_t)(r->nsel ? r->nsel : 1), sizeof *r->sel);
    for (int k = 0; r->sel && k < r->nsel; k++) r->sel[k] = k;
  }
  size_t ns1 = (size_t)(r->nsel ? r->nsel : 1);
  r->sel_name = calloc(ns1, sizeof *r->sel_name);
  r->sel_unit = calloc(ns1, sizeof *r->sel_unit);
  r->sel_kind = calloc(ns1, sizeof *r->sel_kind);
  r->sel_index = calloc(ns1, sizeof *r->sel_index);
  if (!r->sel || !r->sel_name || !r->sel_unit || !r->sel_kind || !r->sel_index)
    return Py_DECREF(r), PyErr_NoMemory();
  for (int k = 0; k < r->nsel; k++) {
    int c = r->sel[k];
    r->sel_name[k] = m->chan_name[c];
    r->sel_unit[k] = m->chan_unit[c];
    r->sel_kind[k] = m->chan_kind[c];
    r->sel_index[k] = m->chan_index[c];
  }
  r->sub = *m;
  r->sub.nchan = r->nsel;
  r->sub.chan_name = r->sel_name;
  r->sub.chan_unit = r->sel_unit;
  r->sub.chan_kind = r->sel_kind;
  r->sub.chan_index = r->sel_index;

  long cap = (long)floor(o.t_end * o.fs + 0.5); /* hz_sample_count */
  if (cap < 0) cap = 0;
  npy_intp dt[1] = {cap}, dv[2] = {r->nsel, cap};
  r->t = PyArray_SimpleNew(1, dt, NPY_DOUBLE);
  r->data = PyArray_SimpleNew(2, dv, NPY_DOUBLE);
  hz_error err = {0};
  r->d = hz_data_new(m, &err);
  if (!r->t || !r->data) return Py_DECREF(r), NULL;
  if (!r->d) return Py_DECREF(r), raise_hz(&err, m->path);

  run_job* j = calloc(1, sizeof *j);
  if (!j) return Py_DECREF(r), PyErr_NoMemory();
  j->m = m;
  j->d = r->d;
  j->o = &r->o;
  j->sel = r->sel;
  j->nsel = r->nsel;
  j->t = PyArray_DATA((PyArrayObject*)r->t);
  j->v = PyArray_DATA((PyArrayObject*)r->data);
  j->cap = cap;
  atomic_init(&j->cancel, 0);
  if (run_blocking(do_run, j, &j->cancel)) {
    free(j);
    Py_DECREF(r);
    return NULL; /* KeyboardInterrupt */
  }
  int rc = j->rc;
  err = j->err;
  long n = j->n;
  free(j);
  if (rc) {
    Py_DECREF(r);
    return raise_hz(&err, m->path);
  }
  r->n = n;
  if (n != cap) { /* fewer samples than announced (cannot happen with the shared sample count) */
    Py_DECREF(r);
    return PyErr_Format(HertzError, "%ld samples recorded, %ld expected", n, cap);
  }
  return (PyObject*)r;
}

static PyObject* Run_get_t(RunObject* self, void* c) { return Py_NewRef(self->t); }
static PyObject* Run_get_data(RunObject* self, void* c) { return Py_NewRef(self->data); }

static PyObject* Run_get_channels(RunObject* self, void* c) {
  PyObject* out = PyList_New(self->nsel);
  for (int k = 0; out && k < self->nsel; k++)
    PyList_SET_ITEM(out, k, Py_BuildValue("(ss)", self->sel_name[k], self->sel_unit[k]));
  return out;
}

static PyObject* Run_get_stats(RunObject* self, void* c) {
  const hz_stats* s = hz_data_stats(self->d);
  return Py_BuildValue(
      "{s:l,s:l,s:l,s:l,s:l,s:l,s:l,s:l,s:d,s:d,s:l}", "steps", s->steps, "rhs_evals", s->rhs_evals,
      "jac_evals", s->jac_evals, "lin_setups", s->lin_setups, "lin_solves", s->lin_solves,
      "nonlin_iters", s->nonlin_iters, "err_test_fails", s->err_test_fails, "nonlin_conv_fails",
      s->nonlin_conv_fails, "last_step", s->last_step, "wall_s", s->wall_s, "samples", s->samples);
}

static PyObject* Run_get_options(RunObject* self, void* c) {
  const hz_options* o = &self->o;
  PyObject* atol = PyDict_New();
  for (int k = 0; atol && k < HZ_NKIND; k++) {
    PyObject* v =
        PyFloat_FromDouble(o->atol[k] > 0 ? o->atol[k] : o->rtol * hz_atol_scale((hz_state_kind)k));
    PyDict_SetItemString(atol, hz_kind_name((hz_state_kind)k), v);
    Py_XDECREF(v);
  }
  return Py_BuildValue("{s:s,s:s,s:d,s:N,s:d,s:d,s:d,s:l,s:O}", "solver", hz_solver_name(o->solver),
                       "linsol", hz_linsol_name(o->linsol), "rtol", o->rtol, "atol", atol, "t_end",
                       o->t_end, "settle", o->settle, "fs", o->fs, "max_steps", o->max_steps,
                       "fd_jacobian", o->fd_jacobian ? Py_True : Py_False);
}

/* Run.write(path): the data file (.csv or .npy) and its sidecar, with the engine's writers —
 * byte for byte what `hertz run --out path` writes for the same run. */
static PyObject* Run_write(RunObject* self, PyObject* args) {
  PyObject* pathobj;
  if (!PyArg_ParseTuple(args, "O&", PyUnicode_FSConverter, &pathobj)) return NULL;
  const char* path = PyBytes_AS_STRING(pathobj);
  hz_error err = {0};
  hz_writer* w = hz_writer_open(path, &self->sub, self->n, &err);
  if (!w) return Py_DECREF(pathobj), raise_hz(&err, NULL);
  const double* t = PyArray_DATA((PyArrayObject*)self->t);
  const double* v = PyArray_DATA((PyArrayObject*)self->data);
  double* row = malloc((size_t)(self->nsel ? self->nsel : 1) * sizeof *row);
  int rc = row ? 0 : -1;
  for (long i = 0; !rc && i < self->n; i++) {
    for (int k = 0; k < self->nsel; k++) row[k] = v[(size_t)k * (size_t)self->n + (size_t)i];
    rc = hz_writer_sample(w, t[i], row, self->nsel);
  }
  free(row);
  if (rc) {
    hz_writer_abort(w);
    Py_DECREF(pathobj);
    hz_error e = {HZ_ERR_IO, ""};
    snprintf(e.msg, sizeof e.msg, "%s: write failed", path);
    return raise_hz(&e, NULL);
  }
  rc = hz_writer_commit(w, &self->sub, &self->o, self->d, &err);
  Py_DECREF(pathobj);
  if (rc) return raise_hz(&err, NULL);
  Py_RETURN_NONE;
}

/* Run.write_sidecar(path, data_file, format): the sidecar alone ("csv" or "npy") */
static PyObject* Run_write_sidecar(RunObject* self, PyObject* args) {
  PyObject* pathobj;
  const char *data_file, *fmt;
  if (!PyArg_ParseTuple(args, "O&ss", PyUnicode_FSConverter, &pathobj, &data_file, &fmt))
    return NULL;
  hz_error err = {0};
  int rc = hz_write_sidecar(PyBytes_AS_STRING(pathobj), data_file,
                            strcmp(fmt, "npy") == 0 ? HZ_FORMAT_NPY : HZ_FORMAT_CSV, &self->sub,
                            &self->o, self->d, &err);
  Py_DECREF(pathobj);
  if (rc) return raise_hz(&err, NULL);
  Py_RETURN_NONE;
}

/* element metadata at this run's mean speeds (what the sidecar lists under elements) */
static PyObject* Run_metadata(RunObject* self, PyObject* unused) {
  meta_list ml = {PyList_New(0), 0};
  if (!ml.list) return NULL;
  hz_model_metadata(&self->sub, hz_data_mean_velocity(self->d), meta_collect, &ml);
  if (ml.bad) return Py_DECREF(ml.list), NULL;
  return ml.list;
}

static PyGetSetDef Run_getset[] = {
    {"t", (getter)Run_get_t, NULL, "sample times, s (n,)", NULL},
    {"data", (getter)Run_get_data, NULL, "channel values (nchannels, n), one row per channel",
     NULL},
    {"channels", (getter)Run_get_channels, NULL, "[(name, unit)] of the rows of data", NULL},
    {"stats", (getter)Run_get_stats, NULL, "solver statistics", NULL},
    {"options", (getter)Run_get_options, NULL, "the solver settings used", NULL},
    {NULL}};

static PyMethodDef Run_methods[] = {
    {"write", (PyCFunction)Run_write, METH_VARARGS,
     "write(path): data file (.csv/.npy) and sidecar"},
    {"write_sidecar", (PyCFunction)Run_write_sidecar, METH_VARARGS,
     "write_sidecar(path, data_file, format): the YAML sidecar alone"},
    {"metadata", (PyCFunction)Run_metadata, METH_NOARGS,
     "element metadata at the run's mean speeds"},
    {NULL}};

static PyTypeObject RunType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "hertz._core.Run",
    .tp_basicsize = sizeof(RunObject),
    .tp_dealloc = (destructor)Run_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The raw result of one integration (see hertz.Result).",
    .tp_methods = Run_methods,
    .tp_getset = Run_getset,
};

/* ---- the operating point and modes (hertz_linear.h) ------------------------------------------ */

static PyObject* array1(const double* x, npy_intp n) {
  PyObject* a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
  if (a && n) memcpy(PyArray_DATA((PyArrayObject*)a), x, (size_t)n * sizeof(double));
  return a;
}

static PyObject* array2(const double* x, npy_intp rows, npy_intp cols) {
  npy_intp d[2] = {rows, cols};
  PyObject* a = PyArray_SimpleNew(2, d, NPY_DOUBLE);
  if (a && rows && cols) memcpy(PyArray_DATA((PyArrayObject*)a), x, (size_t)(rows * cols) * sizeof(double));
  return a;
}

/* the point options from samples / mesh_angle (rad); None: the defaults */
static int point_options(PyObject* samples, PyObject* angle, hz_point_options* o) {
  if (samples && samples != Py_None) {
    long n = PyLong_AsLong(samples);
    if (PyErr_Occurred()) return -1;
    if (n < 1 || n > 1000000) return PyErr_SetString(ModelError, "samples must be 1 to 1000000"), -1;
    o->samples = (int)n;
  }
  if (angle && angle != Py_None) {
    double a = PyFloat_AsDouble(angle);
    if (PyErr_Occurred()) return -1;
    if (!isfinite(a)) return PyErr_SetString(ModelError, "mesh_angle must be finite"), -1;
    o->frozen = 1, o->angle = a;
  }
  return 0;
}

/* the linear analyses poll this (hz_linear_set_cancel) in the thread that runs them */
static int linear_cancel(void* user) { return atomic_load((atomic_int*)user); }

typedef struct static_job {
  const hz_model* m;
  hz_static_options o;
  double* y;
  double* out;
  hz_static_report rep;
  hz_error err;
  int rc;
  atomic_int cancel;
} static_job;

static void do_static(void* p) {
  static_job* j = p;
  hz_linear_set_cancel(linear_cancel, &j->cancel);
  hz_data* d = hz_data_new(j->m, &j->err);
  j->rc = d ? hz_static_solve(j->m, d, &j->o, j->y, &j->rep, &j->err) : HZ_ERR_MEMORY;
  if (!j->rc && j->m->nout) j->rc = hz_point_outputs(j->m, d, &j->o.point, j->y, j->out, &j->err);
  hz_data_free(d);
  hz_linear_set_cancel(NULL, NULL);
}

/* static(samples=None, mesh_angle=None) -> dict: q, v (ndof), outputs (nout), the report */
static PyObject* Model_static(ModelObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"samples", "mesh_angle", NULL};
  PyObject *samples = NULL, *angle = NULL;
  if (!model_ready(self) || !PyArg_ParseTupleAndKeywords(args, kw, "|OO", kwlist, &samples, &angle))
    return NULL;
  const hz_model* m = self->m;
  static_job j;
  memset(&j, 0, sizeof j);
  j.m = m;
  hz_static_options_default(&j.o);
  if (point_options(samples, angle, &j.o.point)) return NULL;
  j.y = calloc((size_t)m->nstate + 1, sizeof *j.y);
  j.out = calloc((size_t)m->nout + 1, sizeof *j.out);
  if (!j.y || !j.out) return free(j.y), free(j.out), PyErr_NoMemory();
  atomic_init(&j.cancel, 0);
  if (run_blocking(do_static, &j, &j.cancel)) return free(j.y), free(j.out), NULL;
  if (j.rc) {
    free(j.y), free(j.out);
    return raise_hz(&j.err, m->path);
  }
  PyObject* r = Py_BuildValue(
      "{s:N,s:N,s:N,s:i,s:d,s:d,s:s,s:d,s:i,s:d}", "q", array1(j.y, m->ndof), "v",
      array1(j.y + m->ndof, m->ndof), "outputs", array1(j.out, m->nout), "iterations", j.rep.iterations,
      "residual", j.rep.residual, "load_scale", j.rep.load_scale, "reference_dof",
      j.rep.ref_dof >= 0 ? m->dof_name[j.rep.ref_dof] : "", "net_load", j.rep.net_load, "samples",
      j.rep.samples, "window_s", j.rep.window);
  free(j.y), free(j.out);
  return r;
}

typedef struct modes_job {
  const hz_model* m;
  hz_modes_options o;
  hz_modes_result r;
  hz_error err;
  int rc;
  atomic_int cancel;
} modes_job;

static void do_modes(void* p) {
  modes_job* j = p;
  hz_linear_set_cancel(linear_cancel, &j->cancel);
  hz_data* d = hz_data_new(j->m, &j->err);
  j->rc = d ? hz_modes(j->m, d, NULL, &j->o, &j->r, &j->err) : HZ_ERR_MEMORY;
  hz_data_free(d);
  hz_linear_set_cancel(NULL, NULL);
}

/* modes(count=0, samples=None, mesh_angle=None) -> dict of arrays, at the static operating point */
static PyObject* Model_modes(ModelObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"count", "samples", "mesh_angle", NULL};
  int count = 0;
  PyObject *samples = NULL, *angle = NULL;
  if (!model_ready(self) || !PyArg_ParseTupleAndKeywords(args, kw, "|iOO", kwlist, &count, &samples, &angle))
    return NULL;
  if (count < 0) return PyErr_SetString(ModelError, "count must be >= 0"), NULL;
  modes_job j;
  memset(&j, 0, sizeof j);
  j.m = self->m;
  hz_modes_options_default(&j.o);
  j.o.count = count;
  if (point_options(samples, angle, &j.o.point)) return NULL;
  atomic_init(&j.cancel, 0);
  if (run_blocking(do_modes, &j, &j.cancel)) return hz_modes_free(&j.r), NULL;
  if (j.rc) return raise_hz(&j.err, self->m->path);
  const hz_modes_result* r = &j.r;
  double* mult = malloc((size_t)(r->nmode + 1) * sizeof *mult);
  for (int k = 0; mult && k < r->nmode; k++) mult[k] = r->multiplicity[k];
  PyObject* out = mult ? Py_BuildValue("{s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:i,s:i}", "frequency_hz",
                                       array1(r->freq_hz, r->nmode), "damped_hz", array1(r->damped_hz, r->nmode),
                                       "damping_ratio", array1(r->damping, r->nmode), "multiplicity",
                                       array1(mult, r->nmode), "shape", array2(r->shape, r->nmode, r->ndof),
                                       "strain", array2(r->strain, r->nmode, r->nelem), "kinetic",
                                       array2(r->kinetic, r->nmode, r->nelem), "rigid", r->nrigid,
                                       "method", r->method)
                       : PyErr_NoMemory();
  free(mult);
  hz_modes_free(&j.r);
  return out;
}

static PyMethodDef Model_methods[] = {
    {"dofs", (PyCFunction)Model_dofs, METH_NOARGS, "[(name, kind, mass, q0, v0, element)]"},
    {"channels", (PyCFunction)Model_channels, METH_NOARGS, "[(name, unit, kind)]"},
    {"elements", (PyCFunction)Model_elements, METH_NOARGS,
     "[(name, type, source, [dofs], [(output, unit)])]"},
    {"params", (PyCFunction)Model_params, METH_NOARGS,
     "[(name, type, value, default, unit, doc, choices, min, max, overridden)]"},
    {"metadata", (PyCFunction)Model_metadata, METH_NOARGS,
     "[(element, key, text, value, unit)] at the model's initial speeds"},
    {"info", (PyCFunction)Model_info, METH_NOARGS, "sizes and simulation defaults"},
    {"run", (PyCFunction)(void (*)(void))Model_run, METH_VARARGS | METH_KEYWORDS,
     "run(t_end, settle, fs, rtol, solver, linsol, max_steps, atol, channels, fd_jacobian) -> Run"},
    {"static", (PyCFunction)(void (*)(void))Model_static, METH_VARARGS | METH_KEYWORDS,
     "static(samples=None, mesh_angle=None) -> dict (hz_static_solve, hz_point_outputs)"},
    {"modes", (PyCFunction)(void (*)(void))Model_modes, METH_VARARGS | METH_KEYWORDS,
     "modes(count=0, samples=None, mesh_angle=None) -> dict of arrays (hz_modes)"},
    {NULL}};

static PyTypeObject ModelType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "hertz._core.Model",
    .tp_basicsize = sizeof(ModelObject),
    .tp_dealloc = (destructor)Model_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "A compiled hertz model: Model(path, sets=[(name, value), ...]).",
    .tp_methods = Model_methods,
    .tp_init = (initproc)Model_init,
    .tp_new = PyType_GenericNew,
};

/* ---- signal analysis (hertz_analysis.h) --------------------------------------------------------
 */

static PyObject* spectrum_result(int rc, hz_spectrum* s) {
  if (rc) {
    PyErr_SetString(PyExc_ValueError, "a spectrum needs at least 8 samples");
    return NULL;
  }
  npy_intp n[1] = {s->nbin};
  PyObject* amp = PyArray_SimpleNew(1, n, NPY_DOUBLE);
  if (amp) memcpy(PyArray_DATA((PyArrayObject*)amp), s->amp, (size_t)s->nbin * sizeof(double));
  double df = s->df;
  hz_spectrum_free(s);
  if (!amp) return NULL;
  return Py_BuildValue("(dN)", df, amp);
}

static PyArrayObject* as_signal(PyObject* x) {
  return (PyArrayObject*)PyArray_FROMANY(x, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
}

static PyObject* py_spectrum(PyObject* mod, PyObject* args) {
  PyObject* x;
  double fs;
  if (!PyArg_ParseTuple(args, "Od", &x, &fs)) return NULL;
  PyArrayObject* a = as_signal(x);
  if (!a) return NULL;
  hz_spectrum s = {0};
  int rc = hz_amplitude_spectrum(PyArray_DATA(a), (long)PyArray_DIM(a, 0), fs, &s);
  Py_DECREF(a);
  return spectrum_result(rc, &s);
}

static PyObject* py_envelope_spectrum(PyObject* mod, PyObject* args) {
  PyObject* x;
  double fs, lo, hi;
  if (!PyArg_ParseTuple(args, "Oddd", &x, &fs, &lo, &hi)) return NULL;
  PyArrayObject* a = as_signal(x);
  if (!a) return NULL;
  hz_spectrum s = {0};
  int rc = hz_envelope_spectrum(PyArray_DATA(a), (long)PyArray_DIM(a, 0), fs, lo, hi, &s);
  Py_DECREF(a);
  return spectrum_result(rc, &s);
}

/* ---- sweeps (hertz_dataset.h) ------------------------------------------------------------------
 */

typedef struct sweep_job {
  hz_sweep sw;
  hz_dataset_options o;
  hz_dataset_report rep;
  hz_error err;
  int rc;
  atomic_int cancel;
  PyObject* progress;                      /* callable(done, total, failed) or NULL */
  PyObject *exc_type, *exc_value, *exc_tb; /* what the progress callback raised: stops the sweep */
} sweep_job;

static void sweep_progress(void* user, long done, long total, long failed) {
  sweep_job* j = user;
  if (!j->progress || atomic_load(&j->cancel)) return;
  PyGILState_STATE g = PyGILState_Ensure();
  PyObject* r = PyObject_CallFunction(j->progress, "lll", done, total, failed);
  if (!r) { /* the callback raised: keep the exception, stop the sweep (it resumes later) */
    if (!j->exc_type) PyErr_Fetch(&j->exc_type, &j->exc_value, &j->exc_tb);
    PyErr_Clear();
    atomic_store(&j->cancel, 1);
  }
  Py_XDECREF(r);
  PyGILState_Release(g);
}

static int sweep_cancel(void* user) {
  sweep_job* j = user;
  return atomic_load(&j->cancel);
}

static void do_sweep(void* p) {
  sweep_job* j = p;
  j->rc = hz_dataset_run(&j->sw, &j->o, &j->rep, &j->err);
}

/* sweep(out, path=None, text=None, name=None, base_dir=None, jobs=0, progress=None, dry_run=False,
 *       shard=(0, 1)) -> report dict */
static PyObject* py_sweep(PyObject* mod, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"out",      "path",    "text",        "name",        "base_dir", "jobs",
                           "progress", "dry_run", "shard_index", "shard_count", NULL};
  PyObject* outobj = NULL;
  PyObject* pathobj = NULL;
  const char *text = NULL, *name = NULL, *base = NULL;
  int jobs = 0, dry = 0;
  long si = 0, sn = 1;
  PyObject* progress = Py_None;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O&|O&zzziOpll", kwlist, PyUnicode_FSConverter,
                                   &outobj, PyUnicode_FSConverter, &pathobj, &text, &name, &base,
                                   &jobs, &progress, &dry, &si, &sn))
    return NULL;
  sweep_job* j = calloc(1, sizeof *j);
  if (!j) return Py_XDECREF(outobj), Py_XDECREF(pathobj), PyErr_NoMemory();
  int rc =
      pathobj ? hz_sweep_load(PyBytes_AS_STRING(pathobj), &j->sw, &j->err)
      : text ? hz_sweep_load_text(text, name ? name : "<sweep>", base ? base : ".", &j->sw, &j->err)
             : (snprintf(j->err.msg, sizeof j->err.msg, "sweep: give a file or a text"),
                j->err.code = HZ_ERR_INPUT);
  if (rc) {
    PyObject* e = raise_hz(&j->err, pathobj ? PyBytes_AS_STRING(pathobj) : name);
    free(j);
    Py_XDECREF(outobj), Py_XDECREF(pathobj);
    return e;
  }
  if (jobs < 0 || si < 0 || sn < 1 || si >= sn) {
    hz_sweep_free(&j->sw);
    free(j);
    Py_XDECREF(outobj), Py_XDECREF(pathobj);
    hz_error e = {HZ_ERR_INPUT, ""};
    snprintf(e.msg, sizeof e.msg, "sweep: need jobs >= 0 and 0 <= shard_index < shard_count, got "
             "jobs %d, shard %ld/%ld", jobs, si, sn);
    return raise_hz(&e, NULL);
  }
  hz_dataset_options_default(&j->o);
  j->o.out_dir = PyBytes_AS_STRING(outobj);
  j->o.jobs = jobs;
  j->o.shard_index = si;
  j->o.shard_count = sn;
  j->o.dry_run = dry;
  j->o.progress = sweep_progress;
  j->o.cancel = sweep_cancel;
  j->o.user = j;
  j->progress = progress != Py_None ? progress : NULL;
  atomic_init(&j->cancel, 0);
  int interrupted = run_blocking(do_sweep, j, &j->cancel);
  hz_sweep_free(&j->sw);
  PyObject* res = NULL;
  if (j->exc_type && !interrupted) {
    PyErr_Restore(j->exc_type, j->exc_value, j->exc_tb);
  } else if (j->exc_type) {
    Py_XDECREF(j->exc_type), Py_XDECREF(j->exc_value), Py_XDECREF(j->exc_tb);
  }
  if (!interrupted && !j->exc_type) {
    if (j->rc)
      res = raise_hz(&j->err, pathobj ? PyBytes_AS_STRING(pathobj) : name);
    else
      res = Py_BuildValue("{s:l,s:l,s:l,s:l,s:O,s:d}", "ncase", j->rep.ncase, "skipped",
                          j->rep.skipped, "done", j->rep.done, "failed", j->rep.failed, "cancelled",
                          j->rep.cancelled ? Py_True : Py_False, "wall_s", j->rep.wall_s);
  }
  free(j);
  Py_XDECREF(outobj), Py_XDECREF(pathobj);
  return res;
}

/* solvers(): the engine's integrator table, in its order */
static PyObject* py_solvers(PyObject* mod, PyObject* noargs) {
  (void)mod, (void)noargs;
  int n = hz_solver_count();
  PyObject* list = PyList_New(n);
  for (int i = 0; list && i < n; i++) {
    unsigned f = hz_solver_flags((hz_solver)i);
    PyObject* d = Py_BuildValue("{s:s,s:s,s:O,s:O,s:O}", "name", hz_solver_name((hz_solver)i),
                                "label", hz_solver_label((hz_solver)i), "constraints",
                                (f & HZ_SOLVER_CONSTRAINTS) ? Py_True : Py_False, "implicit",
                                (f & HZ_SOLVER_IMPLICIT) ? Py_True : Py_False, "linsol",
                                (f & HZ_SOLVER_LINSOL) ? Py_True : Py_False);
    if (!d) return Py_DECREF(list), NULL;
    PyList_SET_ITEM(list, i, d);
  }
  return list;
}

/* merge(out): manifest.csv of a folder whose cases ran in shards */
static PyObject* py_merge(PyObject* mod, PyObject* args) {
  PyObject* outobj;
  if (!PyArg_ParseTuple(args, "O&", PyUnicode_FSConverter, &outobj)) return NULL;
  hz_error err = {0};
  int rc;
  PyThreadState* ts = PyEval_SaveThread();
  rc = hz_dataset_merge(PyBytes_AS_STRING(outobj), &err);
  PyEval_RestoreThread(ts);
  PyObject* res = rc ? raise_hz(&err, NULL) : Py_NewRef(Py_None);
  Py_DECREF(outobj);
  return res;
}

static PyObject* py_types(PyObject* mod, PyObject* unused) {
  int n = hz_type_count();
  PyObject* out = PyList_New(n);
  for (int i = 0; out && i < n; i++) {
    const hze_type* t = hz_type_at(i);
    PyList_SET_ITEM(out, i, Py_BuildValue("(ss)", t->name, t->doc ? t->doc : ""));
  }
  return out;
}

static PyMethodDef module_methods[] = {
    {"spectrum", py_spectrum, METH_VARARGS, "spectrum(x, fs) -> (df, amplitude)"},
    {"envelope_spectrum", py_envelope_spectrum, METH_VARARGS,
     "envelope_spectrum(x, fs, lo, hi) -> (df, amplitude)"},
    {"sweep", (PyCFunction)(void (*)(void))py_sweep, METH_VARARGS | METH_KEYWORDS,
     "sweep(out, path=None, text=None, name=None, base_dir=None, jobs=0, progress=None, "
     "dry_run=False, "
     "shard_index=0, shard_count=1) -> report"},
    {"merge", py_merge, METH_VARARGS, "merge(out): manifest.csv of a folder run in shards"},
    {"solvers", py_solvers, METH_NOARGS, "[{name, label, constraints, implicit, linsol}]"},
    {"element_types", py_types, METH_NOARGS, "[(name, doc)] of the registered element types"},
    {NULL}};

static struct PyModuleDef module_def = {PyModuleDef_HEAD_INIT, "hertz._core",
                                        "The CPython binding of the hertz C API.", -1,
                                        module_methods};

static PyObject* new_error(PyObject* m, const char* name, const char* doc, PyObject* bases) {
  char full[64];
  snprintf(full, sizeof full, "hertz.%s", name);
  PyObject* e = PyErr_NewExceptionWithDoc(full, doc, bases, NULL);
  if (e && PyModule_AddObjectRef(m, name, e)) Py_CLEAR(e);
  return e;
}

PyMODINIT_FUNC PyInit__core(void) {
  import_array();
  PyObject* m = PyModule_Create(&module_def);
  if (!m) return NULL;
  if (PyType_Ready(&ModelType) || PyType_Ready(&RunType)) return Py_DECREF(m), NULL;
  PyModule_AddObjectRef(m, "Model", (PyObject*)&ModelType);
  PyModule_AddObjectRef(m, "Run", (PyObject*)&RunType);
  HertzError =
      new_error(m, "HertzError", "Base class of the errors the hertz engine reports.", NULL);
  PyObject* b1 = HertzError ? PyTuple_Pack(2, HertzError, PyExc_ValueError) : NULL;
  PyObject* b2 = HertzError ? PyTuple_Pack(2, HertzError, PyExc_RuntimeError) : NULL;
  PyObject* b3 = HertzError ? PyTuple_Pack(2, HertzError, PyExc_OSError) : NULL;
  ModelError =
      b1 ? new_error(m, "ModelError",
                     "The model, a parameter or an option is wrong.  The message is the "
                     "engine's (as `hertz run` prints it); .file and .line locate it, .code "
                     "is the CLI's exit status.",
                     b1)
         : NULL;
  SolverError = b2 ? new_error(m, "SolverError",
                               "The integration failed; the message names the time and the DOF or "
                               "element.",
                               b2)
                   : NULL;
  HertzIOError =
      b3 ? new_error(m, "HertzIOError", "A file could not be read or written.", b3) : NULL;
  Py_XDECREF(b1);
  Py_XDECREF(b2);
  Py_XDECREF(b3);
  if (!ModelError || !SolverError || !HertzIOError) return Py_DECREF(m), NULL;
  /* every build has the dataset engine and the linear analyses; the names stay for scripts that
   * test them */
  PyModule_AddIntConstant(m, "HAS_DATASET", 1);
  PyModule_AddIntConstant(m, "HAS_LINEAR", 1);
  PyModule_AddStringConstant(m, "VERSION", HZ_VERSION);
  /* the thread importing the module is normally the main one; ask threading to be sure */
  main_thread_ident = PyThread_get_thread_ident();
  PyObject* threading = PyImport_ImportModule("threading");
  PyObject* mt = threading ? PyObject_CallMethod(threading, "main_thread", NULL) : NULL;
  PyObject* ident = mt ? PyObject_GetAttrString(mt, "ident") : NULL;
  if (ident && PyLong_Check(ident)) main_thread_ident = PyLong_AsUnsignedLong(ident);
  Py_XDECREF(ident);
  Py_XDECREF(mt);
  Py_XDECREF(threading);
  PyErr_Clear();
  return m;
}
