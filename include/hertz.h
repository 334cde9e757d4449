/*
 * hertz.h — the public engine API.
 *
 * Three tiers, as in MuJoCo:
 *   hz_spec   mutable description built by a Lua model file (hz_load_lua) or by C code;
 *   hz_model  immutable, compiled from a spec (hz_compile): flat arrays, sizes and offsets;
 *   hz_data   everything that changes during one run: state, workspace, solver statistics.
 * One hz_data per thread; any number of them may share one hz_model.
 *
 * States.  Every DOF j has a displacement q_j and a velocity v_j; elements may own first-order
 * states z of their own (a filter output, a friction bristle deflection, a motor current);
 * constraint k has a multiplier lambda_k.  The state vector is
 *     y = [q (ndof) | v (ndof) | z (nzstate) | lambda (nconstraint)],
 * and the equations are  q' = v,  M v' = f(t, q, v, z) + G^T lambda,  z' = r(t, q, v, z),
 * 0 = g(t, q, v)  with M diagonal.
 *
 * Errors are values: every call that can fail returns non-zero (or NULL) and fills an hz_error
 * with one line naming the file:line, element and parameter concerned.  Nothing here exits.
 */
#ifndef HERTZ_H
#define HERTZ_H

#include <stdint.h>

#include "hertz_element.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HZ_VERSION "0.1.0"

typedef struct hz_error {
  int code;        /* 0: no error; otherwise an hz_status */
  char msg[1024];  /* one line, no trailing newline */
} hz_error;

typedef enum hz_status {
  HZ_OK = 0,
  HZ_ERR_INPUT = 1,   /* the model or the command line is wrong */
  HZ_ERR_SOLVER = 2,  /* the integration failed (time and DOF in the message) */
  HZ_ERR_IO = 3,      /* a file could not be read or written */
  HZ_ERR_MEMORY = 4
} hz_status;

typedef struct hz_spec hz_spec;
typedef struct hz_data hz_data;

/* ---- declared model parameters (param{} in Lua) ------------------------------------------ */

typedef enum hz_param_type { HZ_PARAM_NUMBER, HZ_PARAM_STRING, HZ_PARAM_BOOL } hz_param_type;

typedef struct hz_model_param {
  char* name;
  hz_param_type type;
  char* value;     /* the value used, as text (numbers printed with %.17g) */
  char* fallback;  /* the declared default, as text */
  char* unit;      /* "" if none */
  char* doc;
  char* choices;   /* "a|b|c" for strings restricted to choices, else NULL */
  double min, max; /* numbers: allowed range (-inf/+inf when not given) */
  int overridden;  /* 1 if set from the command line */
} hz_model_param;

/* ---- channels ---------------------------------------------------------------------------- */

typedef enum hz_chan_kind {
  HZ_CHAN_DISP = 0,   /* q of a DOF */
  HZ_CHAN_VEL = 1,    /* v of a DOF */
  HZ_CHAN_ACC = 2,    /* v' of a DOF, from the right-hand side at the sample */
  HZ_CHAN_ELEMENT = 3, /* an element output */
  HZ_CHAN_ENERGY = 4   /* total kinetic + potential energy (elements that report it), J */
} hz_chan_kind;

/* ---- the compiled model ------------------------------------------------------------------ */

typedef struct hz_model {
  char* name;             /* model name (model "..." in Lua) */
  char* path;             /* model file, or "" */

  /* sizes */
  int ndof;               /* mechanical DOFs */
  int ncon;               /* algebraic constraints (multipliers) */
  int nzstate;            /* element-owned first-order states */
  int nstate;             /* 2*ndof + nzstate + ncon */
  int zadr;               /* first element state in y: 2*ndof */
  int lamadr;             /* first multiplier in y: 2*ndof + nzstate */
  int nelem;              /* element instances */
  int nlocal;             /* sum over elements of their bound DOFs */
  int nout;               /* sum over elements of their outputs */
  int nwork;              /* scratch doubles for all elements */
  int maxlocal;           /* largest nlocal of one element */
  int maxcon;             /* largest constraint count of one element */
  int maxzstate;          /* largest element-state count of one element */

  /* DOFs */
  char** dof_name;        /* (ndof)  "body.x" */
  int* dof_kind;          /* (ndof)  hze_dof_kind */
  double* dof_mass;       /* (ndof)  kg or kg m^2 */
  double* dof_invmass;    /* (ndof)  1/mass */
  int* dof_elem;          /* (ndof)  element that created the DOF */
  double* q0;             /* (ndof)  initial displacement */
  double* v0;             /* (ndof)  initial velocity */

  /* elements */
  const hze_type** elem_type; /* (nelem) */
  char** elem_name;       /* (nelem) */
  char** elem_src;        /* (nelem) "file.lua:12" where the element was declared */
  void** elem_impl;       /* (nelem) private compiled data of the element */
  int* elem_locadr;       /* (nelem) first entry in loc_* */
  int* elem_locnum;       /* (nelem) bound DOFs */
  int* elem_conadr;       /* (nelem) first constraint (global index) */
  int* elem_connum;       /* (nelem) constraints */
  int* elem_outadr;       /* (nelem) first output in out_* */
  int* elem_outnum;       /* (nelem) outputs */
  int* elem_workadr;      /* (nelem) first scratch double */
  int* elem_slotadr;      /* (nelem) first entry in slot_* */
  int* elem_zadr;         /* (nelem) first element state (index into z, not y) */
  int* elem_znum;         /* (nelem) element states */
  int* elem_zslotadr;     /* (nelem) first entry in zslot */
  int* loc_dof;           /* (nlocal) global DOF of each bound DOF */
  int* loc_forced;        /* (nlocal) 1 if the element applies force on it */
  char** out_name;        /* (nout)  element output names */
  char** out_unit;        /* (nout) */

  /* element states (first-order, owned by an element; y index zadr + k) */
  char** z_name;          /* (nzstate) "<element>.<name>" */
  char** z_unit;          /* (nzstate) */
  int* z_elem;            /* (nzstate) owning element */
  double* z0;             /* (nzstate) initial value */
  double* z_scale;        /* (nzstate) smallest meaningful magnitude: atol = rtol * z_scale */

  /* Jacobian pattern: CSC over the states, full diagonal, fixed for the whole run. */
  int nnz;
  int* colptr;            /* (nstate+1) */
  int* rowval;            /* (nnz) */
  int* diag_slot;         /* (nstate)  slot of (i,i) */
  int* qv_slot;           /* (ndof)    slot of (row q_j, col v_j): the identity q' = v */
  int nslot;
  /* Per element, for each forced local row a and local column b (row-major, a over all locals,
   * -1 where a is not forced), the slots of (row v_a, col q_b) and (row v_a, col v_b); then for
   * constraints k: (row v_a, col lambda_k) per local a, and (row g_k, col q_b), (row g_k, col v_b). */
  int* slot_q;            /* (nslot) */
  int* slot_v;            /* (nslot) */
  /* Per element with states (nz states, nl locals), the slots of: (row z_k, col q_b) and
   * (row z_k, col v_b), k-major (nz x nl each); (row z_k, col z_l) (nz x nz); and
   * (row v_a, col z_k), a-major (nl x nz).  -1 where the element declared no coupling. */
  int nzslot;
  int* zslot;             /* (nzslot) */

  /* channels written by a run */
  int nchan;
  char** chan_name;       /* (nchan) */
  char** chan_unit;       /* (nchan) */
  int* chan_kind;         /* (nchan) hz_chan_kind */
  int* chan_index;        /* (nchan) DOF, or global output index */

  /* declared parameters, in declaration order */
  int nparam;
  hz_model_param* param;  /* (nparam) */

  /* simulation defaults from the model file (simulation{}), overridable by options */
  double t_end, settle, fs;

  /* compile-time warnings, per hz_warning_kind (see hz_model_warning) */
  struct hz_warning* warning; /* (HZ_NWARN) */
  int start;              /* simulation{start}: an hz_start, where a run begins */
} hz_model;

/* ---- solver options and statistics ------------------------------------------------------ */

/* Integrators, by index into the engine's integrator table (engine/solve/integrators.c); the
 * three built-ins have names here, any later one is reached by name (hz_solver_from_name). */
/* Where a run begins: the initial{} values, or the static equilibrium about the nominal speeds
 * (hz_static_solve in hertz_linear.h, with its default options). */
typedef enum hz_start { HZ_START_INITIAL = 0, HZ_START_STATIC = 1 } hz_start;

typedef enum hz_solver { HZ_CVODE = 0, HZ_IDA = 1, HZ_ERK = 2 } hz_solver;
/* hz_solver_flags */
#define HZ_SOLVER_CONSTRAINTS 1u /* integrates models with algebraic constraints */
#define HZ_SOLVER_IMPLICIT 2u    /* Newton iterations on the analytic Jacobian */
#define HZ_SOLVER_LINSOL 4u      /* takes a linear-solver choice (hz_options.linsol) */
int hz_solver_count(void);
/* "cvode", "ida", "erk", ...; NULL for an index outside the table */
const char* hz_solver_name(hz_solver s);
unsigned hz_solver_flags(hz_solver s);
/* "CVODE", "IDA", "ARKODE (ERK)", ...: the method, as messages and the sidecar name it; NULL for
 * an index outside the table */
const char* hz_solver_label(hz_solver s);
/* The first integrator of the table whose flags include all of `flags` (e.g.
 * HZ_SOLVER_CONSTRAINTS): 0 and *out set, or -1 when none has them */
int hz_solver_with(unsigned flags, hz_solver* out);
/* 0 and *out set, or -1 for a word that names no integrator */
int hz_solver_from_name(const char* name, hz_solver* out);
/* "cvode, ida or erk": every name, for messages */
const char* hz_solver_names(void);

/* HZ_KLU: KLU on the cached pattern — with CVODE, on the reduced system without the q rows
 * (engine/solve/linsol_reduced.c); HZ_KLU_FULL: KLU on the whole Newton matrix, for comparison;
 * HZ_DENSE: SUNDIALS' dense LU; HZ_LAPACK: LAPACK's blocked dense LU (OpenBLAS where installed),
 * the dense solver to compare KLU against (engine/solve/linsol_lapack.c). */
typedef enum hz_linsol { HZ_KLU = 0, HZ_DENSE = 1, HZ_KLU_FULL = 2, HZ_LAPACK = 3, HZ_NLINSOL } hz_linsol;
const char* hz_linsol_name(hz_linsol s); /* "klu", "dense", "klu-full", "lapack" */
int hz_linsol_from_name(const char* name, hz_linsol* out); /* 0, or -1 */
const char* hz_linsol_names(void);                        /* "klu, dense, klu-full or lapack" */

/* State kinds for default absolute tolerances.  The first HZ_NKIND have a user-settable atol
 * (hz_options.atol); element states have units of their own, so each takes rtol times the scale
 * its element declared (hz_model.z_scale). */
typedef enum hz_state_kind {
  HZ_KIND_DISPLACEMENT = 0, HZ_KIND_ANGLE, HZ_KIND_VELOCITY, HZ_KIND_ANGULAR_VELOCITY,
  HZ_KIND_MULTIPLIER, HZ_NKIND, HZ_KIND_ELEMENT = HZ_NKIND
} hz_state_kind;

/* A diagnostic hook, called once after each accepted integrator step (not after the last one of
 * the run): the time the step reached, its size, the method order it used, and the error-test
 * failures so far (failed attempts are not steps; the running count shows where they happen).
 * It runs inside the integration and must not touch the data; keep it cheap. */
typedef void (*hz_step_fn)(void* user, double t, double h, int order, long err_test_fails);
/* Progress of a run, called at most every 0.25 s of wall time and once with done = 1 at the
 * end: simulated time t out of t_total. */
typedef void (*hz_progress_fn)(void* user, double t, double t_total, int done);

/* ---- warnings ---------------------------------------------------------------------------- */

/* Warnings are values, as in MuJoCo's mjData.warning: the library never prints them; it counts
 * them per kind, keeps the first occurrence, and calls the warning hook (if one is set) the first
 * time each kind occurs in a model or a data.  Compile-time kinds live in the model, run-time
 * kinds in the data. */
typedef enum hz_warning_kind {
  HZ_WARN_ELEMENT = 0,   /* compile: an element's advice (e.g. a fit used outside its range) */
  HZ_WARN_OUTPUT_NONFINITE, /* run: an element output was NaN or Inf at a sample */
  HZ_WARN_ELEMENT_RUN,   /* run: an element's verdict on the run (a gear mesh that never touched) */
  HZ_NWARN
} hz_warning_kind;

typedef struct hz_warning {
  long count;     /* occurrences */
  double t;       /* time of the first, s (compile-time kinds: 0) */
  int elem;       /* element of the first, or -1 */
  char msg[512];  /* the first one, as a line: "file:line: element 'x' (type): ..." */
} hz_warning;

const char* hz_warning_name(hz_warning_kind k); /* "element", "output_nonfinite" */
const hz_warning* hz_model_warning(const hz_model* m, hz_warning_kind k);
const hz_warning* hz_data_warning(const hz_data* d, hz_warning_kind k);
/* Sum of all counts, of the model and (if d is not NULL) of the data. */
long hz_warning_total(const hz_model* m, const hz_data* d);
/* The hook, process-wide: set it before any thread compiles or runs.  NULL: none. */
typedef void (*hz_warning_fn)(void* user, hz_warning_kind k, const hz_warning* w);
void hz_set_warning_hook(hz_warning_fn fn, void* user);
/* A model file's print(...), as one tab-separated line; process-wide, NULL: dropped.  (The CLI
 * prints "hertz: model: <line>" on stderr.) */
typedef void (*hz_print_fn)(void* user, const char* line);
void hz_set_print_hook(hz_print_fn fn, void* user);

typedef struct hz_options {
  hz_solver solver;
  hz_linsol linsol;
  double rtol;
  double atol[HZ_NKIND]; /* <= 0: default rtol * hz_atol_scale(kind) */
  double t_end;          /* recorded duration, s */
  double settle;         /* simulated before recording, s */
  double fs;             /* output sample rate, Hz */
  long max_steps;        /* per output interval */
  int fd_jacobian;       /* 1: let SUNDIALS difference the Jacobian (dense only), for comparison */
  hz_progress_fn on_progress; /* NULL, or called as the run advances (the CLI prints a line) */
  void* on_progress_user;
  hz_step_fn on_step;    /* NULL, or a diagnostic called after each accepted step */
  void* on_step_user;
  int start;             /* hz_start; hz_options_default takes the model's */
  const double* y0;      /* (nstate) start from this state instead (start ignored), or NULL */
  int restarts;          /* after a failed step: re-initialisations at one failure before CVODE
                          * hands over to IDA (hz_options_default: 3; 0: IDA at once; < 0: no
                          * recovery, the failure is reported) */
} hz_options;

typedef struct hz_stats {
  long steps, rhs_evals, jac_evals, lin_setups, lin_solves;
  long err_test_fails, nonlin_iters, nonlin_conv_fails;
  double last_step, wall_s;
  long samples;
  double start_s; /* of wall_s: finding the start (the static operating point), s */
  /* recovery from failed steps (error-test or convergence failures): the integrator is
   * re-initialised at its last good time with a smaller first step, at most 3 times at one
   * failure, and then CVODE hands over to IDA (docs/engine.md, "Recovery") */
  long recoveries;   /* re-initialisations and hand-overs, 0 in a run that needed none */
  double recovery_t; /* time of the first, s (0 when none) */
  int fallback;      /* 1: the run went on with IDA from fallback_t */
  double fallback_t; /* s */
} hz_stats;

/* ---- loading and compiling --------------------------------------------------------------- */

typedef struct hz_override {
  const char* name;
  const char* value;
} hz_override;

/* Run a Lua model file in a sandbox and return its spec.  `sets` override declared parameters;
 * an unknown name or an ill-typed value is an error. */
hz_spec* hz_load_lua(const char* path, const hz_override* sets, int nset, hz_error* err);
void hz_spec_free(hz_spec* spec);

/* ---- building a model in C, without Lua (engine/core/spec_build.c) ------------------------------
 * The spec a model file builds, with the same checks as the Lua constructors: the type must exist,
 * every parameter be the type's, of its kind and in its range; required parameters are checked
 * by hz_compile.  Each call returns 0 or, on failure, a status as every hz_ call does
 * (HZ_ERR_INPUT, HZ_ERR_MEMORY; the same as err->code) with err naming the element, its type and
 * the parameter; hz_spec_element returns the element's index, or -1 on failure (err->code holds the
 * status).
 *
 *   hz_spec* s = hz_spec_create("two_mass", &err);
 *   int m1 = hz_spec_element(s, "body", "m1", &err);
 *   hz_spec_set_number(s, m1, "mass", 1.0, &err);
 *   const char* x[] = {"x"};
 *   hz_spec_set_strings(s, m1, "dofs", x, 1, &err);
 *   int k1 = hz_spec_element(s, "spring", "k1", &err);
 *   hz_spec_set_string(s, k1, "a", "m1.x", &err);     // a DOF: "<body>.<dof>"
 *   hz_spec_set_number(s, k1, "k", 1e4, &err);
 *   hz_spec_initial(s, "m1.x", 1e-3, NAN, &err);      // NAN: not given
 *   hz_spec_channel(s, "x1", "m1.x", "displacement", &err);
 *   hz_model* m = hz_compile(s, &err);
 *   hz_spec_free(s);
 */
hz_spec* hz_spec_create(const char* name, hz_error* err);
int hz_spec_element(hz_spec* s, const char* type, const char* name /* NULL: type_N */, hz_error* err);
/* REAL, INT and BOOL (0/1) parameters */
int hz_spec_set_number(hz_spec* s, int elem, const char* param, double v, hz_error* err);
/* DOF ("body.dof"), BODY and ENUM (one of its choices) parameters */
int hz_spec_set_string(hz_spec* s, int elem, const char* param, const char* v, hz_error* err);
/* REALS (n values), or RECORDS (n = records x fields, field by field in the type's order; an enum
 * field as its choice index) */
int hz_spec_set_numbers(hz_spec* s, int elem, const char* param, const double* v, int n, hz_error* err);
/* STRINGS parameters (a body's dofs) */
int hz_spec_set_strings(hz_spec* s, int elem, const char* param, const char* const* v, int n,
                        hz_error* err);
/* channel{dof=, quantity=}: quantity displacement (NULL), velocity or acceleration */
int hz_spec_channel(hz_spec* s, const char* name, const char* dof, const char* quantity, hz_error* err);
/* channel{element=, output=} */
int hz_spec_element_channel(hz_spec* s, const char* name, const char* element, const char* output,
                            hz_error* err);
/* initial{dof=, disp=, vel=}: NAN leaves a value unset */
int hz_spec_initial(hz_spec* s, const char* dof, double disp, double vel, hz_error* err);
/* simulation{t_end=, settle=, fs=} */
int hz_spec_simulation(hz_spec* s, double t_end, double settle, double fs, hz_error* err);

hz_model* hz_compile(const hz_spec* spec, hz_error* err);
void hz_model_free(hz_model* m);

hz_data* hz_data_new(const hz_model* m, hz_error* err);
void hz_data_free(hz_data* d);

/* ---- evaluation -------------------------------------------------------------------------- */

/* y0: the model's initial state (multipliers zero). */
void hz_initial_state(const hz_model* m, double* y);
/* ydot = the ODE right-hand side (unconstrained models, or constrained with y's multipliers).
 * Returns 0, or non-zero with d's failure record set when an element produced NaN/Inf. */
int hz_rhs(const hz_model* m, hz_data* d, double t, const double* y, double* ydot);
/* vals (nnz, aligned with colptr/rowval) = d(ydot)/dy of hz_rhs. */
int hz_jacobian(const hz_model* m, hz_data* d, double t, const double* y, double* vals);
/* Residual form (IDA): r = [q' - v | v' - M^-1 (f + G^T lambda) | g]. */
int hz_residual(const hz_model* m, hz_data* d, double t, const double* y, const double* yp,
                double* r);
/* vals = dr/dy + cj * dr/dy' on the same pattern. */
int hz_residual_jacobian(const hz_model* m, hz_data* d, double t, const double* y, double cj,
                         double* vals);
/* Consistent multipliers for a constrained model at (t, y): lambda such that the velocity-level
 * constraints stay satisfied (d/dt g = 0); written into y.  No-op without constraints. */
int hz_consistent_multipliers(const hz_model* m, hz_data* d, double t, double* y, hz_error* err);
/* Kinetic + potential energy of the elements that report it, J. */
double hz_energy(const hz_model* m, hz_data* d, double t, const double* y);
/* Channel values at a state (accelerations from the right-hand side). */
int hz_channels(const hz_model* m, hz_data* d, double t, const double* y, double* out);

/* Compare the analytic Jacobian with central finite differences of hz_rhs (or of the residual,
 * for constrained models) at (t, y). */
typedef struct hz_jac_report {
  double worst_rel;   /* worst relative difference over all entries */
  int worst_row, worst_col;
  int missing;        /* finite-difference entries outside the declared pattern */
  int missing_row, missing_col;
  double missing_value;
  int groups;         /* column groups perturbed together (Curtis–Powell–Reid colouring) */
  double worst_analytic, worst_fd; /* the two values at the worst entry */
  /* entries where the force has a kink at (t, y), a contact exactly at its edge: no difference
   * matches the analytic value, but the central differences converge to it as the step shrinks
   * (error ~ h^order), and their extrapolated limit is compared.  slow_row/col: the slowest. */
  int slow;
  int slow_row, slow_col;
  double slow_order;
  /* of those, entries where an element's slope jumps (a linear contact exactly at its edge: an
   * unloaded gear mesh): its analytic share is one side's slope (the limit of its one-sided
   * differences at h and h / 100, which agree on each side) or its open contacts' 0; counted in
   * slow as well, with order 1 */
  int one_sided;
} hz_jac_report;
int hz_jac_check(const hz_model* m, hz_data* d, double t, const double* y, hz_jac_report* rep);
/* Which elements make up one entry (row: a velocity state, col: a displacement or velocity
 * state) of that comparison: fn is called once per element that forces row's DOF and reads
 * col's, with its share of the analytic entry and of the central finite difference.  Elements
 * with states or constraints are left out.  Returns the number reported, -1 out of memory. */
typedef void (*hz_jac_blame_fn)(void* user, int elem, double analytic, double fd);
int hz_jac_blame(const hz_model* m, hz_data* d, double t, const double* y, int row, int col,
                 hz_jac_blame_fn fn, void* user);
/* "v[pinion.x]" / "q[...]" / "z[filter.y]" / "lambda[element]" for state index i;
 * buf >= 96 bytes. */
const char* hz_state_name(const hz_model* m, int i, char* buf, int n);
hz_state_kind hz_state_kind_of(const hz_model* m, int i);
double hz_atol_scale(hz_state_kind kind);

/* ---- running ----------------------------------------------------------------------------- */

void hz_options_default(hz_options* o, const hz_model* m);
/* 0 if the options can run on m (m may be NULL); else an error naming the option and, for the
 * bounded amounts of work (samples, dense matrix size), the limit and how to raise it. */
int hz_options_check(const hz_model* m, const hz_options* o, hz_error* err);

/* Called for every output sample with the channel values; non-zero stops the run (the status is
 * returned as HZ_ERR_IO with err filled by the callback's owner). */
typedef int (*hz_sample_fn)(void* user, double t, const double* chan, int nchan);

int hz_run(const hz_model* m, hz_data* d, const hz_options* o, hz_sample_fn fn, void* user,
           hz_error* err);
const hz_stats* hz_data_stats(const hz_data* d);
/* Mean velocity of each DOF over the recorded interval of the last run (ndof). */
const double* hz_data_mean_velocity(const hz_data* d);
/* The state at the end of the last run (nstate). */
const double* hz_data_state(const hz_data* d);

/* Element metadata for a sidecar: calls each element's metadata hook. */
typedef void (*hz_meta_fn)(void* user, const char* elem, const char* key, const char* text,
                           double value, const char* unit);
void hz_model_metadata(const hz_model* m, const double* mean_v, hz_meta_fn fn, void* user);

/* ---- element tables ---------------------------------------------------------------------- */

/* Tables an element exposes (hze_type.tables), e.g. "mesh_stiffness" of a gear_mesh. */
typedef hze_table hz_table;
/* Whether elements of this type provide table `name`. */
int hz_type_has_table(const hze_type* t, const char* name);
/* Table `name` of the element called `elem`: 0 with *out filled (free it with hz_table_free),
 * or HZ_ERR_INPUT when there is no such element or it has no such table. */
int hz_element_table(const hz_model* m, const char* elem, const char* name, hz_table* out,
                     hz_error* err);
void hz_table_free(hz_table* t);

/* ---- element registry -------------------------------------------------------------------- */

const hze_type* hz_find_type(const char* name);
/* Load element types from a plugin.  `name` is a file name looked up in the plugin path
 * (HERTZ_PLUGIN_PATH, ':'-separated, else the install's lib/hertz/plugins), or a path that must
 * lie inside it.  Checks the ABI version and every type; rejects a name already taken.  Loading
 * the same file twice is a no-op.  Process-wide and thread-safe; plugins stay loaded. */
int hz_load_plugin(const char* name, hz_error* err);
int hz_type_count(void);
const hze_type* hz_type_at(int i);

#ifdef __cplusplus
}
#endif
#endif /* HERTZ_H */
