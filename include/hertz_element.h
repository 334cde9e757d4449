/*
 * hertz_element.h — the element API of hertz.
 *
 * An element is a force law between a few degrees of freedom (DOFs).  It is described by one
 * constant `hze_type` (a vtable plus a parameter table) and has, per compiled model, one private
 * `impl` object that it builds in `declare` from its parameters and then only reads.
 *
 * Life of an element
 *   1. The Lua model calls the element's constructor, e.g. `spring{a="m1.x", k=1e4}`.  The engine
 *      checks every key against `params` (unknown key, wrong type, out of range: error with the
 *      model's file:line) and stores the values in the spec.
 *   2. compile: `declare(b, &impl)` reads parameters (hze_real, hze_enum, ...), creates DOFs
 *      (bodies only) or binds DOF references, declares outputs and algebraic constraints, builds
 *      whatever depends only on geometry (stiffness tables, ...) and returns its impl.
 *      Its local DOF list is fixed from now on; its Jacobian pattern is the dense block
 *      forced-DOFs x all-local-DOFs, declared once (a superset for contacts that open and close).
 *      It may also own first-order states z of its own (hze_new_state), integrated with the
 *      DOFs: z' = rates(t, q, v, z).  It declares which of them read which bound DOFs
 *      (hze_state_reads) and which drive the force on which (hze_state_drives); the Jacobian
 *      pattern holds exactly these couplings, plus each element's z x z block.
 *   3. run: `forces(impl, ev, f)` adds generalized forces on its local DOFs; `rates` writes
 *      z'; `jacobian` adds their derivatives into dense local blocks that the engine scatters
 *      into the global CSC matrix through slots computed at compile time.  None may allocate,
 *      print, or keep state between calls: the right-hand side must be a pure function of
 *      (t, q, v, z, lambda).
 *
 * Conventions: SI units; local arrays are row-major, element-local (index a = 0..nlocal-1 in the
 * order the element bound its DOFs).  Ground is not a DOF: a reference to ground returns
 * HZE_GROUND and the element treats that side as fixed.
 */
#ifndef HERTZ_ELEMENT_H
#define HERTZ_ELEMENT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever hze_type or any function below changes in a way that breaks binaries.
 * 2: element states (hze_eval.z, hze_jac's z blocks, hze_type.rates, hze_new_state).
 * 3: hze_type.mesh (what a gear mesh publishes for the planetary frequencies). */
#define HZE_ABI_VERSION 3

#define HZE_GROUND (-1)  /* returned by hze_bind_dof for a reference to ground */
#define HZE_FAILED (-2)  /* returned by hze_bind_dof / hze_new_dof / hze_new_state on failure
                            (the error is recorded; declare should return non-zero) */

/* ---- parameters ------------------------------------------------------------------------- */

typedef enum hze_param_kind {
  HZE_REAL,  /* a number in SI units */
  HZE_INT,   /* an integer */
  HZE_BOOL,  /* true / false */
  HZE_ENUM,  /* one word of `choices` ("rect|halfsine"); read as its index */
  HZE_DOF,   /* the name of a DOF ("pinion.theta"), or "ground" when HZE_MAY_BE_GROUND */
  HZE_BODY,  /* the name of a body; the element binds its sub-DOFs ("<body>.x") */
  HZE_REALS, /* an array of numbers */
  HZE_STRINGS, /* an array of words (e.g. the DOF names a body creates) */
  HZE_RECORDS  /* a list of tables, each checked against `fields` (REAL/INT/BOOL/ENUM only);
                  read back as n x nfields doubles, enums as their index */
} hze_param_kind;

/* hze_param.flags */
#define HZE_REQUIRED 1u       /* no default: the model must give it */
#define HZE_MIN_EXCLUSIVE 2u  /* value must be > min (otherwise >= min) */
#define HZE_MAX_EXCLUSIVE 4u  /* value must be < max */
#define HZE_MAY_BE_GROUND 8u  /* HZE_DOF / HZE_BODY: may be absent or "ground" */
#define HZE_REQUIRED_WHEN 16u /* has a default or may be absent, but is required in some
                               configurations, which `check` enforces: the doc ends with
                               "; required WHEN" naming them (`hertz elements` shows it) */

typedef struct hze_param {
  const char* name;     /* key in the Lua table */
  hze_param_kind kind;
  const char* unit;     /* SI unit of the value ("N/m"), "" if dimensionless */
  double def;           /* default (REAL/INT/BOOL/ENUM index); ignored if HZE_REQUIRED */
  double min, max;      /* allowed range for REAL/INT, inclusive unless flagged */
  unsigned flags;
  const char* choices;  /* HZE_ENUM: words separated by '|', the first is index 0 */
  const char* doc;      /* one line for `hertz params` and the docs */
  const struct hze_param* fields; /* HZE_RECORDS: the fields of one record */
  int nfields;
} hze_param;

/* ---- the state an element sees ---------------------------------------------------------- */

typedef struct hze_eval {
  double t;              /* time, s */
  const double* q;       /* (nlocal) generalized displacements of the bound DOFs */
  const double* v;       /* (nlocal) generalized velocities */
  const double* lambda;  /* (nconstraint) multipliers of this element's constraints, or NULL */
  double* work;          /* (nwork) scratch reserved by hze_reserve_work, or NULL */
  const double* z;       /* (nzstate) this element's own states (hze_new_state), or NULL */
} hze_eval;

/* Jacobian blocks, zeroed by the engine before each call; row-major local.  Only rows of forced
 * DOFs are used.  dfdl/dgdq/dgdv exist only for elements with constraints (else NULL). */
typedef struct hze_jac {
  double* dfdq;  /* (nlocal x nlocal)      d f_a / d q_b */
  double* dfdv;  /* (nlocal x nlocal)      d f_a / d v_b */
  double* dfdl;  /* (nlocal x nconstraint) d f_a / d lambda_k */
  double* dgdq;  /* (nconstraint x nlocal) d g_k / d q_b */
  double* dgdv;  /* (nconstraint x nlocal) d g_k / d v_b */
  /* exist only for elements with states (else NULL); entries outside the declared couplings are
   * ignored (hz_jac_check reports them as missing) */
  double* dfdz;  /* (nlocal x nzstate)  d f_a / d z_k */
  double* dzdq;  /* (nzstate x nlocal)  d z'_k / d q_b */
  double* dzdv;  /* (nzstate x nlocal)  d z'_k / d v_b */
  double* dzdz;  /* (nzstate x nzstate) d z'_k / d z_l */
} hze_jac;

/* ---- declaring (compile time only) ------------------------------------------------------ */

typedef struct hze_build hze_build; /* opaque: the engine's view of one element being compiled */

typedef enum hze_dof_kind {
  HZE_DISPLACEMENT = 0, /* m; its velocity in m/s */
  HZE_ANGLE = 1         /* rad; its velocity in rad/s */
} hze_dof_kind;

/* hze_bind_dof roles */
#define HZE_FORCED 1 /* the element applies generalized force on this DOF */
#define HZE_READ 0   /* the element only reads it (e.g. a shaft angle that places the balls) */

/* Parameter values, by index into the type's `params` table. */
double hze_real(const hze_build* b, int param);
int hze_int(const hze_build* b, int param);
int hze_bool(const hze_build* b, int param);
int hze_enum(const hze_build* b, int param);
const double* hze_reals(const hze_build* b, int param, int* n);
const char* hze_string_at(const hze_build* b, int param, int i, int* n); /* HZE_STRINGS */
/* HZE_RECORDS: *n records of nfields doubles each, row-major (NULL when none). */
const double* hze_records(const hze_build* b, int param, int* n);
int hze_is_set(const hze_build* b, int param); /* 1 if the model gave it explicitly */
const char* hze_name(const hze_build* b);      /* the element's instance name */

/* Create a DOF "<element name>.<suffix>" with its mass (kg) or inertia (kg m^2), which must be
 * > 0.  Returns its local index.  Used by bodies. */
int hze_new_dof(hze_build* b, const char* suffix, hze_dof_kind kind, double mass);

/* Bind the DOF named by parameter `param` (HZE_DOF; sub == NULL) or "<body>.<sub>" (HZE_BODY).
 * Returns the local index, or HZE_GROUND.  The same global DOF bound twice returns the same local
 * index.  Fails (returns HZE_FAILED and records the error) when the DOF does not exist. */
int hze_bind_dof(hze_build* b, int param, const char* sub, int role);

/* Add lumped mass to a bound DOF (e.g. a housing mass on an existing DOF). */
void hze_add_mass(hze_build* b, int local, double mass);

/* Mass (kg) or inertia (kg m^2) of a bound DOF as declared by the bodies so far. */
double hze_dof_mass(const hze_build* b, int local);

/* Kind of a bound DOF (translation or rotation), to validate what a model connects. */
hze_dof_kind hze_dof_kind_of(const hze_build* b, int local);

/* Declare an output channel of this element ("force", "N"); returns its index. */
int hze_output(hze_build* b, const char* name, const char* unit);

/* Declare an algebraic constraint g(t, q, v) = 0 with multiplier lambda; returns its index. */
int hze_constraint(hze_build* b);

/* Declare a first-order state "<element name>.<name>" owned by this element, with its unit,
 * initial value and scale (> 0: the smallest magnitude that matters, in its unit; the absolute
 * tolerance is rtol * scale).  Returns its index in ev->z, or HZE_FAILED. */
int hze_new_state(hze_build* b, const char* name, const char* unit, double z0, double scale);
/* z'_state depends on q and v of bound DOF `local` (pattern: row z, columns q_local, v_local). */
void hze_state_reads(hze_build* b, int state, int local);
/* The force on bound DOF `local` (which must be forced) depends on z_state. */
void hze_state_drives(hze_build* b, int state, int local);

/* The engine's default absolute-tolerance scale of a quantity of this kind (m, rad, m/s or
 * rad/s: velocity 0 or 1), the one the DOFs get (hz_atol_scale): a state that follows such a
 * quantity (a filter of a displacement) declares it, times its gain, as its scale. */
double hze_atol_scale(hze_dof_kind kind, int velocity);

/* Reserve n doubles of per-run scratch (ev->work). */
void hze_reserve_work(hze_build* b, int n);

/* Memory the element keeps for its runs (a stiffness table, per-ball constants): count x size
 * bytes, zeroed, counted against the model's memory budget (HERTZ_MAX_MODEL_MB, which covers
 * everything compiling a model allocates).  NULL with the compile failed — a message naming the
 * element, the bytes and the limit — when the budget would be exceeded or memory is short.  The
 * element frees it with free() in `destroy`. */
void* hze_alloc(hze_build* b, size_t count, size_t size);
/* The same account for memory the element allocated by other means (a helper's tables):
 * 0, or nonzero with the compile failed as above. */
int hze_account(hze_build* b, size_t count, size_t size);

/* Report an error about parameter `param` (-1: the element as a whole).  Returns a non-zero
 * status to return from declare/check.  The engine prefixes file:line, element and parameter. */
int hze_fail(hze_build* b, int param, const char* fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* A warning, with the same prefix: counted in the model (HZ_WARN_ELEMENT, hz_model_warning);
 * the library does not print it, the program that compiled the model decides. */
void hze_warn(hze_build* b, int param, const char* fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* ---- deterministic random numbers (compile time) ----------------------------------------- */

/* splitmix64: a small seeded generator for what an element draws once when it is compiled (a
 * slip process, random phases), so that the same model, parameters and seed give bit-identical
 * runs.  hze_rng_seed mixes the user's seed, a tag (the element's name: hze_name) and an index
 * into a state; hze_rng_next advances it; hze_rng_uniform gives [0, 1).  Never in `forces`. */
uint64_t hze_rng_seed(uint64_t seed, const char* tag, uint64_t k);
uint64_t hze_rng_next(uint64_t* state);
double hze_rng_uniform(uint64_t* state);

/* ---- run metadata (sidecar) ------------------------------------------------------------- */

typedef struct hze_meta hze_meta; /* opaque: writes key/value pairs into the run's sidecar */
void hze_meta_real(hze_meta* m, const char* key, double value, const char* unit);
void hze_meta_text(hze_meta* m, const char* key, const char* value);

/* ---- tables an element exposes to tools ------------------------------------------------- */

/* A named table of an element, e.g. a gear mesh's stiffness over the pinion angle: columns with
 * names and SI units, and a few summary numbers.  The table owns everything; build it with
 * hze_table_alloc / hze_table_column / hze_table_value and release it with hze_table_free. */
typedef struct hze_table {
  int ncol;
  long nrow;
  char** col_name;   /* (ncol) */
  char** col_unit;   /* (ncol) "" if dimensionless */
  double* v;         /* (nrow x ncol) row-major */
  int nvalue;
  char** value_name; /* (nvalue) summary numbers */
  char** value_unit; /* (nvalue) */
  double* value;     /* (nvalue) */
} hze_table;

/* 0, or -1 out of memory (the table is then empty). */
int hze_table_alloc(hze_table* t, int ncol, long nrow, int nvalue);
int hze_table_column(hze_table* t, int j, const char* name, const char* unit);
int hze_table_value(hze_table* t, int j, const char* name, const char* unit, double v);
void hze_table_free(hze_table* t);

/* ---- what a gear mesh publishes -------------------------------------------------------- */

/* A mesh between two gears, as the engine's analyses see it (the planetary frequencies, the
 * carried bodies of the operating point): the local indices (as bound in declare, or
 * HZE_GROUND) of the two members' rotations and of the carrier rotation that turns the centre
 * line, their tooth counts, and whether the gear is a ring.  In a planetary set the sun is the
 * pinion of the external meshes, the ring the gear of the internal ones, the planets the others
 * (physics.md 13.6). */
typedef struct hze_mesh {
  int pinion, gear; /* local indices of the members' rotations */
  int carrier;      /* local index of the carrier's rotation, or HZE_GROUND: fixed centre line */
  int z_pinion, z_gear;
  int internal;     /* 1: the gear is a ring (internal teeth) */
} hze_mesh;

/* ---- the vtable ------------------------------------------------------------------------- */

typedef struct hze_type {
  int abi_version;       /* HZE_ABI_VERSION at the time the element was built */
  const char* name;      /* Lua constructor name: letters, digits, '_' */
  const char* doc;       /* one paragraph */
  const hze_param* params;
  int nparam;
  unsigned flags;        /* HZE_TYPE_* */

  /* Cross-parameter validation beyond the ranges of `params` (may be NULL). */
  int (*check)(hze_build* b);
  /* Bind/create DOFs, declare outputs/constraints/work, precompute; *impl may stay NULL. */
  int (*declare)(hze_build* b, void** impl);
  void (*destroy)(void* impl);

  /* f[a] += generalized force on local DOF a; g[k] = constraint residual (NULL if none). */
  void (*forces)(const void* impl, const hze_eval* ev, double* f, double* g);
  /* Analytic derivatives of forces (may be NULL for elements with constant forces). */
  void (*jacobian)(const void* impl, const hze_eval* ev, hze_jac* jac);
  /* out[k] for each declared output (may be NULL). */
  void (*outputs)(const void* impl, const hze_eval* ev, double* out);
  /* Potential energy stored in the element, J (may be NULL: none, or not conservative). */
  double (*energy)(const void* impl, const hze_eval* ev);
  /* Facts for the sidecar; ev->v holds the mean velocities over the recorded run (may be NULL). */
  void (*metadata)(const void* impl, const hze_eval* ev, hze_meta* m);
  /* zdot[k] = z'_k for each state the element declared (NULL for elements without states). */
  void (*rates)(const void* impl, const hze_eval* ev, double* zdot);

  /* Named tables for tools (may be NULL): `tables` lists the names (NULL-terminated), `table`
   * fills `out` with one of them from the compiled impl; 0, -1 for an unknown name or OOM. */
  const char* const* tables;
  int (*table)(const void* impl, const char* name, hze_table* out);

  /* After a run (may be NULL): nonzero when the element has a warning about the run as a whole,
   * its text in msg (n bytes; the engine prefixes the element's file:line and name).  work is the
   * element's scratch as the run left it. */
  int (*after_run)(const void* impl, const double* work, char* msg, int n);

  /* A gear mesh (may be NULL: the element is none): fills `out` from the compiled impl and
   * returns 1, or 0 when this instance is no mesh. */
  int (*mesh)(const void* impl, hze_mesh* out);
} hze_type;

/* hze_type.flags */
#define HZE_TYPE_CREATES_DOFS 1u /* declare() calls hze_new_dof; compiled before all others */
#define HZE_TYPE_CARRIES 2u      /* every angle it binds carries the points it binds round it (a
                                    pin on a carrier): the operating point's carried bodies */

/* ---- out-of-tree elements --------------------------------------------------------------- */

/* A plugin (a shared object) exports one symbol, `hze_plugin_entry`, of this type:
 *
 *     static const hze_type* const types[] = {&my_spring_type};
 *     HZE_PLUGIN(types);
 *
 * Build it against the installed headers: cc -shared -fPIC $(pkg-config --cflags hertz) ...
 * It links against nothing: the hze_* functions come from the program that loads it. */
typedef struct hze_plugin {
  int abi_version;              /* HZE_ABI_VERSION */
  int ntypes;
  const hze_type* const* types; /* (ntypes) */
} hze_plugin;

#define HZE_PLUGIN_SYMBOL "hze_plugin_entry"
#define HZE_PLUGIN(types_array)                                                               \
  __attribute__((visibility("default"))) const hze_plugin hze_plugin_entry = {                \
      HZE_ABI_VERSION, (int)(sizeof(types_array) / sizeof((types_array)[0])), (types_array)}

#ifdef __cplusplus
}
#endif
#endif /* HERTZ_ELEMENT_H */
