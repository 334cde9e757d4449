/*
 * internal.h — what the engine's core, solvers and analyses share and users do not see: the
 * mutable spec, the element build context, the per-run data, the integrator table.  The small
 * utilities (hzu_*) are in util.h, which is all that io/ and dataset/ may need of the core.
 */
#ifndef HZ_INTERNAL_H
#define HZ_INTERNAL_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include "hertz.h"
#include "util.h"

/* ---- the spec (engine/core/spec.c) ----------------------------------------------------------- */

typedef struct hz_value {
  int set;      /* given by the model */
  double num;   /* REAL, INT, BOOL, ENUM index */
  char* str;    /* DOF, BODY */
  double* arr;  /* REALS (n) */
  char** strs;  /* STRINGS (n) */
  int n;
} hz_value;

typedef struct hz_spec_elem {
  const hze_type* type;
  char* name;
  char* src;     /* "file:line" */
  hz_value* val; /* (type->nparam) */
} hz_spec_elem;

typedef struct hz_spec_chan {
  char* name;
  char* target;  /* DOF name, or element name */
  char* output;  /* element output name (HZ_CHAN_ELEMENT) */
  int kind;      /* hz_chan_kind */
  char* src;
} hz_spec_chan;

typedef struct hz_spec_init {
  char* dof;
  double q, v;
  int has_q, has_v;
  char* src;
} hz_spec_init;

struct hz_spec {
  char* name;
  char* path;
  hz_spec_elem* elem;
  int nelem, capelem;
  hz_spec_chan* chan;
  int nchan, capchan;
  hz_spec_init* init;
  int ninit, capinit;
  hz_model_param* param;
  int nparam, capparam;
  double t_end, settle, fs; /* <= 0: not given */
  int start;                /* simulation{start}: hz_start */
};

hz_spec* hz_spec_new(const char* name, const char* path);
/* Adds an element of `type` with every parameter at its default; returns it or NULL (OOM). */
hz_spec_elem* hz_spec_add_element(hz_spec* s, const hze_type* type, const char* name,
                                  const char* src);
/* Validates and stores one parameter value; 0 or non-zero with a message in err (no prefix). */
int hz_spec_set_real(hz_spec_elem* e, int param, double v, hz_error* err);
int hz_spec_check_range(const hze_param* p, double v, hz_error* err);
/* Every required parameter of every element given (the C builder's check; Lua checks at once). */
int hz_spec_check_required(const hz_spec* s, hz_error* err);
void hz_value_free(hz_value* v);

/* Names a model gives (docs/lua.md "Names"): HZ_NAME_IDENT for elements and the DOFs of a body
 * ([A-Za-z0-9_-]), HZ_NAME_FULL for models, channels and parameters (also '.' and ':'); the first
 * character a letter, a digit or '_'; at most HZ_NAME_MAX bytes; `len` counts embedded NULs.
 * 0, or non-zero with "<what> '<the name, escaped>': <why>" in err. */
#define HZ_NAME_MAX 128
enum { HZ_NAME_IDENT, HZ_NAME_FULL };
int hz_spec_check_name(const char* what, const char* s, size_t len, int set, hz_error* err);
/* Channel names the data files already use ("t", the time column): 1 if `s` is one. */
int hz_spec_reserved_channel(const char* s);
/* `s` (n bytes) as a quoted-safe text for a message: printable ASCII as is, the rest as \xHH,
 * at most 48 characters shown.  out must hold 256 bytes. */
const char* hz_spec_escape(const char* s, size_t n, char* out, size_t size);

/* ---- element build context (engine/core/compile.c) ------------------------------------------- */

struct hze_build {
  const hz_spec_elem* se;
  struct hz_compiler* c; /* the model under construction: DOF tables grow during compile */
  int index;             /* element index in the model */
  int* loc;           /* bound global DOFs */
  int* forced;
  int nloc, caploc;
  char** outname;
  char** outunit;
  int nout, capout;
  int ncon;
  int nwork;
  /* element states */
  char** zname;
  char** zunit;
  double* z0;
  double* zscale;
  int nz, capz;
  int* zpair;             /* (3 npair) declared couplings: {0 reads / 1 drives, state, local} */
  int npair, cappair;
  hz_error* err;
  int failed;
};

/* ---- per-run data (engine/core/data.c) ------------------------------------------------------- */

typedef struct hz_failure {
  int set;
  double t;
  int elem;  /* -1 if unknown */
  int state; /* -1 if unknown */
  char what[160];
} hz_failure;

struct hz_data {
  const hz_model* m;
  double* f;        /* (ndof) assembled generalized forces */
  double* lq;       /* (maxlocal) gathered local q */
  double* lv;       /* (maxlocal) gathered local v */
  double* lf;       /* (maxlocal) local forces */
  double* lg;       /* (maxcon) local constraint residuals */
  double* jq;       /* (maxlocal^2) */
  double* jv;       /* (maxlocal^2) */
  double* jl;       /* (maxlocal*maxcon) */
  double* jgq;      /* (maxcon*maxlocal) */
  double* jgv;      /* (maxcon*maxlocal) */
  double* work;     /* (nwork) element scratch */
  double* g;        /* (ncon) constraint residuals */
  double* ydot;     /* (nstate) for channels */
  double* y;        /* (nstate) state at the end of the last run */
  double* vmean;    /* (ndof) mean velocities over the recorded run */
  double* eout;     /* (nout) element outputs */
  double* tol_rel;  /* (nstate) relative tolerance of the current run per state (0: angles) */
  double* tol_abs;  /* (nstate) absolute tolerance of the current run per state */
  double* zd;       /* (nzstate) assembled element-state rates */
  double* jfz;      /* (maxlocal*maxzstate) */
  double* jzq;      /* (maxzstate*maxlocal) */
  double* jzv;      /* (maxzstate*maxlocal) */
  double* jzz;      /* (maxzstate^2) */
  hz_stats stats;
  hz_failure fail;
  hz_warning warning[HZ_NWARN]; /* run-time warnings of the last run */
};

/* A model file's print() line, to the print hook (engine/core/warning.c). */
void hzu_model_print(const char* line);
/* Count one warning of kind k in w (HZ_NWARN entries); calls the hook on the first. */
void hz_warn_count(hz_warning* w, hz_warning_kind k, double t, int elem, const char* msg);

/* Assemble f (and g, and the element-state rates zd) at a state; 0, or -1 with d->fail set on a
 * non-finite force or rate. */
int hz_assemble_forces(const hz_model* m, hz_data* d, double t, const double* y);
/* Element i's view of state y: its local q, v gathered into d->lq, d->lv, and ev filled (its own
 * states and multipliers are read in place from y, its scratch from d->work). */
void hz_gather(const hz_model* m, hz_data* d, int i, double t, const double* y, hze_eval* ev);
/* The model-level Jacobian pieces, scattered into vals: dfdq, dfdv (scaled by 1/mass, with sign
 * `fsign`), and constraint blocks; used by hz_jacobian and hz_residual_jacobian. */
void hz_assemble_jacobian(const hz_model* m, hz_data* d, double t, const double* y, double fsign,
                          double* vals);
/* The Jacobian's pattern filled with the sum of the magnitudes of each entry's element
 * contributions (the identity of q' = v included): the scale of an entry whose contributions
 * cancel, for the Jacobian check. */
void hz_jacobian_magnitude(const hz_model* m, hz_data* d, double t, const double* y, double* vals);

/* ---- states and tolerances (engine/core/state.c) ------------------------------------------- */

/* d->tol_rel, d->tol_abs from the options (at the start of a run).  The weight of state i is
 * 1 / (tol_rel_i |y_i| + tol_abs_i); angles are weighted absolutely (tol_rel 0). */
void hz_tolerances(const hz_model* m, const hz_options* o, hz_data* d);
/* w = 1 / (tol_rel |y| + tol_abs): the integrators' error weights. */
void hz_error_weights(const hz_model* m, const hz_data* d, const double* y, double* w);

/* ---- integrators (engine/solve/) ------------------------------------------------------------ */

/* An integrator opened on one run: the output loop (engine/solve/solve.c) drives it and never
 * the other way round. */
typedef struct hz_stepper {
  void* self;
  int (*advance)(void* self, double tout, double* t); /* to tout; < 0 (its flag) on failure */
  const double* (*state)(void* self);                 /* the current state (nstate) */
  int (*stats)(void* self, hz_stats* st);             /* 0, or non-zero if they cannot be read */
  /* after a failure: the current time, estimated local errors and error weights (nstate) */
  void (*failure)(void* self, double* t, const double** ele, const double** w);
  void (*close)(void* self);
  /* NULL, or re-initialise at (t, y) with the first step h0 (the counters keep adding up):
   * the recovery from a failed step; 0, or non-zero if the integrator refused */
  int (*restart)(void* self, double t, const double* y, double h0);
} hz_stepper;

/* a += b for the counters of hz_stats (steps, evaluations, setups, solves, failures) */
void hz_stats_add(hz_stats* a, const hz_stats* b);

/* One line of the integrator table (engine/solve/integrators.c).  `open` sets the integrator up
 * from d->y (initial state, consistent multipliers) and fills *st; on failure it returns a
 * status with err filled, or HZ_ERR_SOLVER with d->fail set (a non-finite state or force). */
typedef struct hz_integrator {
  const char* name;  /* "cvode": the word users type */
  const char* label; /* "CVODE": for messages */
  unsigned flags;    /* HZ_SOLVER_* */
  int (*open)(const hz_model* m, hz_data* d, const hz_options* o, hz_stepper* st, hz_error* err);
} hz_integrator;

/* The table entry of s, or NULL. */
const hz_integrator* hz_integrator_of(hz_solver s);

/* Explain a solver failure: time, and the state with the largest weighted local error. */
void hz_explain_failure(const hz_model* m, hz_data* d, const char* solver, int flag, double t,
                        const double* ele, const double* ewt, hz_error* err);

/* ---- registry (engine/core/registry.c) ----------------------------------------------------- */

extern const hze_type* const hz_builtin_types[];
extern const int hz_builtin_count;

#endif /* HZ_INTERNAL_H */
