/*
 * compile.c — spec -> immutable model.
 *
 * Order of work:
 *   1. elements whose type creates DOFs (bodies) declare first, in model order, so that every
 *      other element can bind DOFs by name whatever order the model file used;
 *   2. the other elements check their parameters, bind DOFs, declare outputs, constraints and
 *      scratch, and precompute what depends only on geometry;
 *   3. initial conditions and channels are resolved by name;
 *   4. the Jacobian pattern is built once: CSC over y = [q | v | z | lambda] with the full
 *      diagonal, the identity block of q' = v, each element's dense block forced-DOFs x
 *      bound-DOFs, and for elements with states the couplings they declared plus their z x z
 *      block.
 *      For every element the engine stores the slot of each (row, column) it may write, so the
 *      run-time assembly is a scatter through precomputed indices.
 */
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

struct hz_compiler {
  hz_model* m;
  hzu_map dofmap;
  int capdof;
  int caploc, capout, capslot, capz;
  /* the element-state couplings every element declared, until the pattern is built */
  int* zpair;   /* (3 npair) {0 reads / 1 drives, state, local}, element-local indices */
  int npair, cappair;
  int* pairadr; /* (nelem) first pair of each element */
  int* pairnum; /* (nelem) its pairs */
  size_t mem_used; /* bytes charged against the model's memory budget (HZU_LIM_MODEL_MB) */
  hz_error* err;
};

/* Charge `bytes` (n x size) against the model's memory budget; -1 with err set when it would
 * be exceeded (or n x size overflows).  `who` names what asks, for the message. */
static int charge(struct hz_compiler* c, size_t n, size_t size, const char* who, hz_error* err) {
  size_t bytes, limit = (size_t)hzu_limit(HZU_LIM_MODEL_MB) << 20;
  if (hzu_mul_size(n, size, &bytes) || bytes > limit - c->mem_used) {
    hzu_error(err, HZ_ERR_INPUT,
              "%s (%.4g MiB) would exceed the model's memory budget of %ld MiB, of which %.4g "
              "MiB is taken (raise it with %s)",
              who, (double)n * (double)size / 1048576.0, hzu_limit(HZU_LIM_MODEL_MB),
              (double)c->mem_used / 1048576.0, hzu_limit_env(HZU_LIM_MODEL_MB));
    return -1;
  }
  c->mem_used += bytes;
  return 0;
}

/* ---- the hze_ build API ----------------------------------------------------------------- */

static const hze_param* param_of(const hze_build* b, int p) {
  return (p >= 0 && p < b->se->type->nparam) ? &b->se->type->params[p] : NULL;
}

static void vfail(hze_build* b, int p, const char* fmt, va_list ap);
static void fail_internal(hze_build* b, int p, const char* fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* api_check, as Lua's lapi.c does: cheap checks of the arguments element code passes in.  A bad
 * index or a parameter of the wrong kind fails the compile with a message naming the element,
 * instead of reading or writing outside the arrays. */
#define NUMERIC_KINDS ((1u << HZE_REAL) | (1u << HZE_INT) | (1u << HZE_BOOL) | (1u << HZE_ENUM))
static int api_param(const hze_build* b, int p, unsigned kinds, const char* fn) {
  const hze_param* pp = param_of(b, p);
  if (pp && ((1u << pp->kind) & kinds)) return 1;
  fail_internal((hze_build*)b, -1, "internal: %s(%d): %s", fn, p,
                pp ? "parameter of another kind" : "no such parameter");
  return 0;
}
static int api_local(const hze_build* b, int local, const char* fn) {
  if (local >= 0 && local < b->nloc) return 1;
  fail_internal((hze_build*)b, -1, "internal: %s: local DOF %d is not bound (%d bound)", fn, local,
                b->nloc);
  return 0;
}

double hze_real(const hze_build* b, int p) {
  return api_param(b, p, NUMERIC_KINDS, "hze_real") ? b->se->val[p].num : NAN;
}
int hze_int(const hze_build* b, int p) {
  return api_param(b, p, NUMERIC_KINDS, "hze_int") ? (int)b->se->val[p].num : 0;
}
int hze_bool(const hze_build* b, int p) {
  return api_param(b, p, NUMERIC_KINDS, "hze_bool") ? b->se->val[p].num != 0.0 : 0;
}
int hze_enum(const hze_build* b, int p) {
  return api_param(b, p, NUMERIC_KINDS, "hze_enum") ? (int)b->se->val[p].num : 0;
}
int hze_is_set(const hze_build* b, int p) {
  return api_param(b, p, ~0u, "hze_is_set") ? b->se->val[p].set : 0;
}
const char* hze_name(const hze_build* b) { return b->se->name; }

const double* hze_reals(const hze_build* b, int p, int* n) {
  *n = 0;
  if (!api_param(b, p, (1u << HZE_REALS) | (1u << HZE_RECORDS), "hze_reals")) return NULL;
  *n = b->se->val[p].arr ? b->se->val[p].n : 0;
  return b->se->val[p].arr;
}

const double* hze_records(const hze_build* b, int p, int* n) {
  *n = 0;
  if (!api_param(b, p, 1u << HZE_RECORDS, "hze_records")) return NULL;
  *n = b->se->val[p].arr ? b->se->val[p].n : 0;
  return b->se->val[p].arr;
}

const char* hze_string_at(const hze_build* b, int p, int i, int* n) {
  *n = 0;
  if (!api_param(b, p, 1u << HZE_STRINGS, "hze_string_at")) return NULL;
  const hz_value* v = &b->se->val[p];
  *n = v->strs ? v->n : 0;
  return (v->strs && i >= 0 && i < v->n) ? v->strs[i] : NULL;
}

static void vfail(hze_build* b, int p, const char* fmt, va_list ap) {
  char msg[640];
  vsnprintf(msg, sizeof msg, fmt, ap);
  const hze_param* pp = param_of(b, p);
  if (pp)
    hzu_error(b->err, HZ_ERR_INPUT, "%s: element '%s' (%s): parameter '%s': %s", b->se->src,
              b->se->name, b->se->type->name, pp->name, msg);
  else
    hzu_error(b->err, HZ_ERR_INPUT, "%s: element '%s' (%s): %s", b->se->src, b->se->name,
              b->se->type->name, msg);
  b->failed = 1;
}

static void fail_internal(hze_build* b, int p, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  if (!b->failed) vfail(b, p, fmt, ap); /* keep the first error */
  va_end(ap);
}

int hze_fail(hze_build* b, int p, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail(b, p, fmt, ap);
  va_end(ap);
  return HZ_ERR_INPUT;
}

/* A warning is counted in the model (HZ_WARN_ELEMENT); the library prints nothing. */
void hze_warn(hze_build* b, int p, const char* fmt, ...) {
  char msg[640], line[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  const hze_param* pp = param_of(b, p);
  snprintf(line, sizeof line, "%s: element '%s' (%s)%s%s%s: %s", b->se->src, b->se->name,
           b->se->type->name, pp ? ": parameter '" : "", pp ? pp->name : "", pp ? "'" : "", msg);
  hz_warn_count(b->c->m->warning, HZ_WARN_ELEMENT, 0.0, b->index, line);
}

static int bind_global(hze_build* b, int g, int role) {
  for (int a = 0; a < b->nloc; a++)
    if (b->loc[a] == g) {
      b->forced[a] |= role;
      return a;
    }
  int cap = b->caploc;
  if (hzu_reserve(&b->loc, &cap, b->nloc + 1, sizeof *b->loc) ||
      hzu_reserve(&b->forced, &b->caploc, b->nloc + 1, sizeof *b->forced)) {
    hzu_error(b->err, HZ_ERR_MEMORY, "out of memory");
    b->failed = 1;
    return HZE_FAILED;
  }
  b->loc[b->nloc] = g;
  b->forced[b->nloc] = role;
  return b->nloc++;
}

int hze_new_dof(hze_build* b, const char* suffix, hze_dof_kind kind, double mass) {
  struct hz_compiler* c = b->c;
  hz_model* m = c->m;
  if (!suffix || !*suffix || (kind != HZE_DISPLACEMENT && kind != HZE_ANGLE)) {
    fail_internal(b, -1, "internal: hze_new_dof: needs a name and a kind");
    return HZE_FAILED;
  }
  if (!(mass > 0.0) || !isfinite(mass)) {
    hze_fail(b, -1, "DOF '%s' needs a mass or inertia > 0, got %g", suffix, mass);
    return HZE_FAILED;
  }
  char* name = hzu_printf("%s.%s", b->se->name, suffix);
  if (!name) return HZE_FAILED;
  if (hzu_map_get(&c->dofmap, name) >= 0) {
    hze_fail(b, -1, "DOF '%s' is declared twice", name);
    free(name);
    return HZE_FAILED;
  }
  int n = m->ndof, cap = c->capdof;
  if (hzu_reserve(&m->dof_name, &cap, n + 1, sizeof *m->dof_name) ||
      (cap = c->capdof, hzu_reserve(&m->dof_kind, &cap, n + 1, sizeof *m->dof_kind)) ||
      (cap = c->capdof, hzu_reserve(&m->dof_mass, &cap, n + 1, sizeof *m->dof_mass)) ||
      (cap = c->capdof, hzu_reserve(&m->dof_elem, &cap, n + 1, sizeof *m->dof_elem)) ||
      hzu_map_put(&c->dofmap, name, n)) {
    free(name);
    hzu_error(b->err, HZ_ERR_MEMORY, "out of memory");
    b->failed = 1;
    return HZE_FAILED;
  }
  c->capdof = cap;
  m->dof_name[n] = name;
  m->dof_kind[n] = kind;
  m->dof_mass[n] = mass;
  m->dof_elem[n] = b->index;
  m->ndof = n + 1;
  return bind_global(b, n, HZE_FORCED);
}

int hze_bind_dof(hze_build* b, int p, const char* sub, int role) {
  const hze_param* pp = param_of(b, p);
  if (!pp || (pp->kind != HZE_DOF && pp->kind != HZE_BODY)) {
    hze_fail(b, p, "internal: hze_bind_dof(%d): parameter is not a DOF or body reference", p);
    return HZE_FAILED;
  }
  const hz_value* v = &b->se->val[p];
  if (!v->str || strcmp(v->str, "ground") == 0) {
    if (pp->flags & HZE_MAY_BE_GROUND) return HZE_GROUND;
    hze_fail(b, p, "is required (the name of a %s)", pp->kind == HZE_DOF ? "DOF" : "body");
    return HZE_FAILED;
  }
  char* name = sub ? hzu_printf("%s.%s", v->str, sub) : hzu_strdup(v->str);
  if (!name) return HZE_FAILED;
  int g = hzu_map_get(&b->c->dofmap, name);
  if (g < 0) {
    hze_fail(b, p, "no DOF named '%s'%s", name,
             sub ? " (does that body declare this DOF?)" : " (dangling reference)");
    free(name);
    return HZE_FAILED;
  }
  free(name);
  return bind_global(b, g, role);
}

void hze_add_mass(hze_build* b, int local, double mass) {
  if (!api_local(b, local, "hze_add_mass")) return;
  if (!(mass >= 0.0) || !isfinite(mass)) {
    hze_fail(b, -1, "added mass must be finite and >= 0, got %g", mass);
    return;
  }
  b->c->m->dof_mass[b->loc[local]] += mass;
}

double hze_dof_mass(const hze_build* b, int local) {
  return api_local(b, local, "hze_dof_mass") ? b->c->m->dof_mass[b->loc[local]] : NAN;
}

hze_dof_kind hze_dof_kind_of(const hze_build* b, int local) {
  return api_local(b, local, "hze_dof_kind_of") ? (hze_dof_kind)b->c->m->dof_kind[b->loc[local]]
                                                 : HZE_DISPLACEMENT;
}

int hze_output(hze_build* b, const char* name, const char* unit) {
  if (!name || !*name) {
    fail_internal(b, -1, "internal: hze_output: an output needs a name");
    return -1;
  }
  int cap = b->capout;
  if (hzu_reserve(&b->outname, &cap, b->nout + 1, sizeof *b->outname) ||
      hzu_reserve(&b->outunit, &b->capout, b->nout + 1, sizeof *b->outunit)) {
    b->failed = 1;
    return -1;
  }
  b->outname[b->nout] = hzu_strdup(name);
  b->outunit[b->nout] = hzu_strdup(unit ? unit : "");
  return b->nout++;
}

int hze_constraint(hze_build* b) { return b->ncon++; }
void hze_reserve_work(hze_build* b, int n) {
  if (n < 0 || n > (1 << 24) || b->nwork > (1 << 24)) {
    fail_internal(b, -1, "internal: hze_reserve_work(%d): out of range", n);
    return;
  }
  b->nwork += n;
}

int hze_account(hze_build* b, size_t count, size_t size) {
  hz_error e = {0};
  if (b->failed) return 1;
  if (charge(b->c, count, size, "its tables", &e)) return hze_fail(b, -1, "%s", e.msg);
  return 0;
}

void* hze_alloc(hze_build* b, size_t count, size_t size) {
  hz_error e = {0};
  if (b->failed) return NULL; /* the first failure's message stands */
  if (charge(b->c, count, size, "its tables", &e)) {
    hze_fail(b, -1, "%s", e.msg);
    return NULL;
  }
  void* p = calloc(count ? count : 1, size ? size : 1);
  if (!p) hze_fail(b, -1, "out of memory (%.4g MiB for its tables)", (double)count * (double)size / 1048576.0);
  return p;
}

int hze_new_state(hze_build* b, const char* name, const char* unit, double z0, double scale) {
  if (!name || !*name) {
    fail_internal(b, -1, "internal: hze_new_state: a state needs a name");
    return HZE_FAILED;
  }
  if (!isfinite(z0) || !(scale > 0.0) || !isfinite(scale)) {
    hze_fail(b, -1, "state '%s': needs a finite initial value and a scale > 0 (got %g, %g)", name,
             z0, scale);
    return HZE_FAILED;
  }
  for (int k = 0; k < b->nz; k++)
    if (strcmp(b->zname[k], name) == 0) {
      hze_fail(b, -1, "state '%s' is declared twice", name);
      return HZE_FAILED;
    }
  int cap = b->capz, cap2 = b->capz, cap3 = b->capz;
  if (hzu_reserve(&b->zname, &cap, b->nz + 1, sizeof *b->zname) ||
      hzu_reserve(&b->zunit, &cap2, b->nz + 1, sizeof *b->zunit) ||
      hzu_reserve(&b->z0, &cap3, b->nz + 1, sizeof *b->z0) ||
      hzu_reserve(&b->zscale, &b->capz, b->nz + 1, sizeof *b->zscale)) {
    hzu_error(b->err, HZ_ERR_MEMORY, "out of memory");
    b->failed = 1;
    return HZE_FAILED;
  }
  b->zname[b->nz] = hzu_printf("%s.%s", b->se->name, name);
  b->zunit[b->nz] = hzu_strdup(unit ? unit : "");
  b->z0[b->nz] = z0;
  b->zscale[b->nz] = scale;
  if (!b->zname[b->nz] || !b->zunit[b->nz]) {
    free(b->zname[b->nz]);
    free(b->zunit[b->nz]);
    hzu_error(b->err, HZ_ERR_MEMORY, "out of memory");
    b->failed = 1;
    return HZE_FAILED;
  }
  return b->nz++;
}

static void add_pair(hze_build* b, int what, int state, int local, const char* fn) {
  if (state < 0 || state >= b->nz) {
    fail_internal(b, -1, "internal: %s: no state %d (%d declared)", fn, state, b->nz);
    return;
  }
  if (!api_local(b, local, fn)) return;
  if (hzu_reserve(&b->zpair, &b->cappair, 3 * (b->npair + 1), sizeof *b->zpair)) {
    hzu_error(b->err, HZ_ERR_MEMORY, "out of memory");
    b->failed = 1;
    return;
  }
  int* p = b->zpair + 3 * b->npair++;
  p[0] = what, p[1] = state, p[2] = local;
}
void hze_state_reads(hze_build* b, int state, int local) {
  add_pair(b, 0, state, local, "hze_state_reads");
}
void hze_state_drives(hze_build* b, int state, int local) {
  add_pair(b, 1, state, local, "hze_state_drives");
}

/* ---- compile ---------------------------------------------------------------------------- */

static int append_element(struct hz_compiler* c, hze_build* b) {
  hz_model* m = c->m;
  int i = b->index;
  int cap = c->caploc;
  if (hzu_reserve(&m->loc_dof, &cap, m->nlocal + b->nloc, sizeof *m->loc_dof) ||
      hzu_reserve(&m->loc_forced, &c->caploc, m->nlocal + b->nloc, sizeof *m->loc_forced))
    return -1;
  m->elem_locadr[i] = m->nlocal;
  m->elem_locnum[i] = b->nloc;
  for (int a = 0; a < b->nloc; a++) {
    m->loc_dof[m->nlocal + a] = b->loc[a];
    m->loc_forced[m->nlocal + a] = b->forced[a] != 0;
  }
  m->nlocal += b->nloc;
  cap = c->capout;
  if (hzu_reserve(&m->out_name, &cap, m->nout + b->nout, sizeof *m->out_name) ||
      hzu_reserve(&m->out_unit, &c->capout, m->nout + b->nout, sizeof *m->out_unit))
    return -1;
  m->elem_outadr[i] = m->nout;
  m->elem_outnum[i] = b->nout;
  for (int k = 0; k < b->nout; k++) {
    m->out_name[m->nout + k] = b->outname[k];
    m->out_unit[m->nout + k] = b->outunit[k];
  }
  m->nout += b->nout;
  m->elem_conadr[i] = m->ncon;
  m->elem_connum[i] = b->ncon;
  m->ncon += b->ncon;
  m->elem_workadr[i] = m->nwork;
  m->nwork += b->nwork;
  if (b->nloc > m->maxlocal) m->maxlocal = b->nloc;
  if (b->ncon > m->maxcon) m->maxcon = b->ncon;
  /* element states and their declared couplings */
  int n = m->nzstate + b->nz, c1 = c->capz, c2 = c->capz, c3 = c->capz, c4 = c->capz;
  if (b->nz && (hzu_reserve(&m->z_name, &c1, n, sizeof *m->z_name) ||
                hzu_reserve(&m->z_unit, &c2, n, sizeof *m->z_unit) ||
                hzu_reserve(&m->z_elem, &c3, n, sizeof *m->z_elem) ||
                hzu_reserve(&m->z0, &c4, n, sizeof *m->z0) ||
                hzu_reserve(&m->z_scale, &c->capz, n, sizeof *m->z_scale)))
    return -1;
  m->elem_zadr[i] = m->nzstate;
  m->elem_znum[i] = b->nz;
  for (int k = 0; k < b->nz; k++) {
    m->z_name[m->nzstate + k] = b->zname[k];
    m->z_unit[m->nzstate + k] = b->zunit[k];
    m->z_elem[m->nzstate + k] = i;
    m->z0[m->nzstate + k] = b->z0[k];
    m->z_scale[m->nzstate + k] = b->zscale[k];
  }
  m->nzstate = n;
  if (b->nz > m->maxzstate) m->maxzstate = b->nz;
  if (hzu_reserve(&c->zpair, &c->cappair, 3 * (c->npair + b->npair), sizeof *c->zpair)) return -1;
  c->pairadr[i] = c->npair;
  c->pairnum[i] = b->npair;
  if (b->npair) memcpy(c->zpair + 3 * c->npair, b->zpair, (size_t)(3 * b->npair) * sizeof *b->zpair);
  c->npair += b->npair;
  return 0;
}

static int compile_element(struct hz_compiler* c, const hz_spec_elem* se, int i) {
  hze_build b;
  memset(&b, 0, sizeof b);
  b.se = se;
  b.c = c;
  b.index = i;
  b.err = c->err;
  void* impl = NULL;
  int rc = 0;
  if (se->type->check) rc = se->type->check(&b);
  if (!rc && !b.failed) rc = se->type->declare(&b, &impl);
  if (!rc && !b.failed && b.nz && !se->type->rates)
    rc = hze_fail(&b, -1, "internal: declares %d state(s) but has no rates hook", b.nz);
  for (int k = 0; !rc && !b.failed && k < b.npair; k++)
    if (b.zpair[3 * k] == 1 && !b.forced[b.zpair[3 * k + 2]])
      rc = hze_fail(&b, -1, "internal: state %d drives local DOF %d, which it does not force",
                    b.zpair[3 * k + 1], b.zpair[3 * k + 2]);
  if (rc || b.failed) {
    if (!c->err->code) hze_fail(&b, -1, "declare failed");
    if (impl && se->type->destroy) se->type->destroy(impl);
    rc = HZ_ERR_INPUT;
  } else {
    c->m->elem_impl[i] = impl;
    if (append_element(c, &b)) rc = hzu_error(c->err, HZ_ERR_MEMORY, "out of memory");
    b.nout = 0; /* ownership of the names moved to the model */
    b.nz = 0;
  }
  for (int k = 0; k < b.nz; k++) {
    free(b.zname[k]);
    free(b.zunit[k]);
  }
  free(b.zname);
  free(b.zunit);
  free(b.z0);
  free(b.zscale);
  free(b.zpair);
  for (int k = 0; k < b.nout; k++) {
    free(b.outname[k]);
    free(b.outunit[k]);
  }
  free(b.outname);
  free(b.outunit);
  free(b.loc);
  free(b.forced);
  return rc;
}

static int cmp_u64(const void* a, const void* b) {
  uint64_t x = *(const uint64_t*)a, y = *(const uint64_t*)b;
  return (x > y) - (x < y);
}

/* slot of (row, col), or -1 */
static int find_slot(const hz_model* m, int row, int col) {
  int lo = m->colptr[col], hi = m->colptr[col + 1] - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (m->rowval[mid] == row) return mid;
    if (m->rowval[mid] < row) lo = mid + 1;
    else hi = mid - 1;
  }
  return -1;
}

static int elem_slots(const hz_model* m, int i) {
  int n = m->elem_locnum[i], k = m->elem_connum[i];
  return n * n + 2 * k * n;
}

/* zslot entries of element i: (z x q), (z x v), (z x z), (v x z) */
static int elem_zslots(const hz_model* m, int i) {
  int n = m->elem_locnum[i], z = m->elem_znum[i];
  return 3 * z * n + z * z;
}

static int build_pattern(hz_model* m, struct hz_compiler* c, hz_error* err) {
  int nd = m->ndof, ns = m->nstate;
  long cap = 2L * ns + nd, nslot = 0, nzslot = 0;
  for (int i = 0; i < m->nelem; i++) {
    cap += 2L * elem_slots(m, i) + elem_zslots(m, i);
    nslot += elem_slots(m, i);
    nzslot += elem_zslots(m, i);
  }
  /* the sort keys (freed below) bound the pattern; the two slot maps and the state slots stay */
  if (nslot > INT_MAX || nzslot > INT_MAX)
    return hzu_error(err, HZ_ERR_INPUT, "the Jacobian pattern is too large (%ld slots)", nslot + nzslot);
  if (charge(c, (size_t)cap, sizeof(uint64_t) + sizeof(int), "the Jacobian pattern", err) ||
      charge(c, (size_t)(2 * nslot + nzslot), sizeof(int), "the elements' Jacobian slots", err))
    return err->code;
  uint64_t* key = malloc((size_t)cap * sizeof *key);
  if (!key) return hzu_error(err, HZ_ERR_MEMORY, "out of memory building the Jacobian pattern");
  long n = 0;
#define PUT(r, c) (key[n++] = ((uint64_t)(uint32_t)(c) << 32) | (uint32_t)(r))
  for (int s = 0; s < ns; s++) PUT(s, s);
  for (int j = 0; j < nd; j++) PUT(j, nd + j);
  for (int i = 0; i < m->nelem; i++) {
    int adr = m->elem_locadr[i], nl = m->elem_locnum[i];
    for (int a = 0; a < nl; a++) {
      if (!m->loc_forced[adr + a]) continue;
      int ra = nd + m->loc_dof[adr + a];
      for (int b = 0; b < nl; b++) {
        PUT(ra, m->loc_dof[adr + b]);
        PUT(ra, nd + m->loc_dof[adr + b]);
      }
    }
    for (int k = 0; k < m->elem_connum[i]; k++) {
      int lk = m->lamadr + m->elem_conadr[i] + k;
      for (int a = 0; a < nl; a++) {
        if (m->loc_forced[adr + a]) PUT(nd + m->loc_dof[adr + a], lk);
        PUT(lk, m->loc_dof[adr + a]);
        PUT(lk, nd + m->loc_dof[adr + a]);
      }
    }
    int z0 = m->zadr + m->elem_zadr[i], nz = m->elem_znum[i];
    for (int k = 0; k < nz; k++)
      for (int l = 0; l < nz; l++) PUT(z0 + k, z0 + l);
    for (int p = c->pairadr[i]; p < c->pairadr[i] + c->pairnum[i]; p++) {
      const int* pr = c->zpair + 3 * p;
      int zk = z0 + pr[1], g = m->loc_dof[adr + pr[2]];
      if (pr[0] == 0) {
        PUT(zk, g);
        PUT(zk, nd + g);
      } else {
        PUT(nd + g, zk);
      }
    }
  }
#undef PUT
  qsort(key, (size_t)n, sizeof *key, cmp_u64);
  long u = 0;
  for (long t = 0; t < n; t++)
    if (u == 0 || key[t] != key[u - 1]) key[u++] = key[t];
  m->nnz = (int)u;
  m->colptr = calloc((size_t)ns + 1, sizeof *m->colptr);
  m->rowval = malloc((size_t)(u ? u : 1) * sizeof *m->rowval);
  m->diag_slot = malloc((size_t)ns * sizeof *m->diag_slot);
  m->qv_slot = malloc((size_t)(nd ? nd : 1) * sizeof *m->qv_slot);
  if (!m->colptr || !m->rowval || !m->diag_slot || !m->qv_slot) {
    free(key);
    return hzu_error(err, HZ_ERR_MEMORY, "out of memory building the Jacobian pattern");
  }
  for (long t = 0; t < u; t++) {
    m->colptr[(key[t] >> 32) + 1]++;
    m->rowval[t] = (int)(key[t] & 0xffffffffu);
  }
  for (int s = 0; s < ns; s++) m->colptr[s + 1] += m->colptr[s];
  free(key);
  for (int s = 0; s < ns; s++) m->diag_slot[s] = find_slot(m, s, s);
  for (int j = 0; j < nd; j++) m->qv_slot[j] = find_slot(m, j, nd + j);

  /* per-element slots */
  m->nslot = 0;
  for (int i = 0; i < m->nelem; i++) m->nslot += elem_slots(m, i);
  m->slot_q = malloc((size_t)(m->nslot ? m->nslot : 1) * sizeof *m->slot_q);
  m->slot_v = malloc((size_t)(m->nslot ? m->nslot : 1) * sizeof *m->slot_v);
  if (!m->slot_q || !m->slot_v) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  int at = 0;
  for (int i = 0; i < m->nelem; i++) {
    int adr = m->elem_locadr[i], nl = m->elem_locnum[i], nk = m->elem_connum[i];
    m->elem_slotadr[i] = at;
    for (int a = 0; a < nl; a++)
      for (int b = 0; b < nl; b++, at++) {
        if (!m->loc_forced[adr + a]) {
          m->slot_q[at] = m->slot_v[at] = -1;
          continue;
        }
        int ra = nd + m->loc_dof[adr + a], cb = m->loc_dof[adr + b];
        m->slot_q[at] = find_slot(m, ra, cb);
        m->slot_v[at] = find_slot(m, ra, nd + cb);
      }
    for (int k = 0; k < nk; k++)
      for (int a = 0; a < nl; a++, at++) {
        int lk = m->lamadr + m->elem_conadr[i] + k;
        m->slot_q[at] = m->loc_forced[adr + a] ? find_slot(m, nd + m->loc_dof[adr + a], lk) : -1;
        m->slot_v[at] = -1;
      }
    for (int k = 0; k < nk; k++)
      for (int b = 0; b < nl; b++, at++) {
        int lk = m->lamadr + m->elem_conadr[i] + k;
        m->slot_q[at] = find_slot(m, lk, m->loc_dof[adr + b]);
        m->slot_v[at] = find_slot(m, lk, nd + m->loc_dof[adr + b]);
      }
  }

  /* element-state slots: -1 everywhere, then the declared couplings and the z x z block */
  m->nzslot = 0;
  for (int i = 0; i < m->nelem; i++) m->nzslot += elem_zslots(m, i);
  m->zslot = malloc((size_t)(m->nzslot ? m->nzslot : 1) * sizeof *m->zslot);
  if (!m->zslot) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  for (int t = 0; t < m->nzslot; t++) m->zslot[t] = -1;
  at = 0;
  for (int i = 0; i < m->nelem; i++) {
    int adr = m->elem_locadr[i], nl = m->elem_locnum[i], nz = m->elem_znum[i];
    int z0 = m->zadr + m->elem_zadr[i];
    m->elem_zslotadr[i] = at;
    int *zq = m->zslot + at, *zv = zq + nz * nl, *zz = zv + nz * nl, *fz = zz + nz * nz;
    for (int k = 0; k < nz; k++)
      for (int l = 0; l < nz; l++) zz[k * nz + l] = find_slot(m, z0 + k, z0 + l);
    for (int p = c->pairadr[i]; p < c->pairadr[i] + c->pairnum[i]; p++) {
      const int* pr = c->zpair + 3 * p;
      int k = pr[1], b = pr[2], g = m->loc_dof[adr + b];
      if (pr[0] == 0) {
        zq[k * nl + b] = find_slot(m, z0 + k, g);
        zv[k * nl + b] = find_slot(m, z0 + k, nd + g);
      } else {
        fz[b * nz + k] = find_slot(m, nd + g, z0 + k);
      }
    }
    at += elem_zslots(m, i);
  }
  return 0;
}

static int resolve_channels(const hz_spec* s, hz_model* m, struct hz_compiler* c, hz_error* err) {
  static const char* dof_units[2][3] = {{"m", "m/s", "m/s^2"}, {"rad", "rad/s", "rad/s^2"}};
  int n = s->nchan ? s->nchan : m->ndof;
  m->chan_name = calloc((size_t)(n ? n : 1), sizeof *m->chan_name);
  m->chan_unit = calloc((size_t)(n ? n : 1), sizeof *m->chan_unit);
  m->chan_kind = calloc((size_t)(n ? n : 1), sizeof *m->chan_kind);
  m->chan_index = calloc((size_t)(n ? n : 1), sizeof *m->chan_index);
  if (!m->chan_name || !m->chan_unit || !m->chan_kind || !m->chan_index)
    return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  m->nchan = n;
  if (!s->nchan) { /* no channel declared: every displacement */
    for (int j = 0; j < n; j++) {
      m->chan_name[j] = hzu_strdup(m->dof_name[j]);
      m->chan_unit[j] = hzu_strdup(dof_units[m->dof_kind[j]][0]);
      m->chan_kind[j] = HZ_CHAN_DISP;
      m->chan_index[j] = j;
    }
    return 0;
  }
  hzu_map names = {0};
  int rc = 0;
  for (int k = 0; k < n && !rc; k++) {
    const hz_spec_chan* sc = &s->chan[k];
    if (hzu_map_get(&names, sc->name) >= 0) {
      rc = hzu_error(err, HZ_ERR_INPUT, "%s: channel '%s' is declared twice", sc->src, sc->name);
      break;
    }
    hzu_map_put(&names, sc->name, k);
    m->chan_name[k] = hzu_strdup(sc->name);
    m->chan_kind[k] = sc->kind;
    if (sc->kind == HZ_CHAN_ENERGY) {
      m->chan_unit[k] = hzu_strdup("J");
      continue;
    }
    if (sc->kind != HZ_CHAN_ELEMENT) {
      int j = hzu_map_get(&c->dofmap, sc->target);
      if (j < 0) {
        rc = hzu_error(err, HZ_ERR_INPUT, "%s: channel '%s': no DOF named '%s'", sc->src,
                       sc->name, sc->target);
        break;
      }
      m->chan_index[k] = j;
      m->chan_unit[k] = hzu_strdup(dof_units[m->dof_kind[j]][sc->kind]);
      continue;
    }
    int e = -1;
    for (int i = 0; i < m->nelem; i++)
      if (strcmp(m->elem_name[i], sc->target) == 0) e = i;
    if (e < 0) {
      rc = hzu_error(err, HZ_ERR_INPUT, "%s: channel '%s': no element named '%s'", sc->src,
                     sc->name, sc->target);
      break;
    }
    int o = -1;
    for (int t = 0; t < m->elem_outnum[e]; t++)
      if (strcmp(m->out_name[m->elem_outadr[e] + t], sc->output) == 0) o = m->elem_outadr[e] + t;
    if (o < 0) {
      char* known = hzu_name_list((const char* const*)m->out_name + m->elem_outadr[e], m->elem_outnum[e]);
      rc = hzu_error(err, HZ_ERR_INPUT, "%s: channel '%s': element '%s' (%s) has no output '%s' (it has: %s)",
                     sc->src, sc->name, sc->target, m->elem_type[e]->name, sc->output,
                     known && *known ? known : "none");
      free(known);
      break;
    }
    m->chan_index[k] = o;
    m->chan_unit[k] = hzu_strdup(m->out_unit[o]);
  }
  hzu_map_free(&names);
  return rc;
}

static char* dup_or_empty(const char* s) { return hzu_strdup(s ? s : ""); }

static int copy_params(const hz_spec* s, hz_model* m) {
  m->nparam = s->nparam;
  m->param = calloc((size_t)(s->nparam ? s->nparam : 1), sizeof *m->param);
  if (!m->param) return -1;
  for (int i = 0; i < s->nparam; i++) {
    const hz_model_param* a = &s->param[i];
    hz_model_param* p = &m->param[i];
    *p = *a;
    p->name = dup_or_empty(a->name);
    p->value = dup_or_empty(a->value);
    p->fallback = dup_or_empty(a->fallback);
    p->unit = dup_or_empty(a->unit);
    p->doc = dup_or_empty(a->doc);
    p->choices = a->choices ? hzu_strdup(a->choices) : NULL;
  }
  return 0;
}

static void free_compiler(struct hz_compiler* c) {
  hzu_map_free(&c->dofmap);
  free(c->zpair);
  free(c->pairadr);
  free(c->pairnum);
}

hz_model* hz_compile(const hz_spec* s, hz_error* err) {
  if (!s) return hzu_error(err, HZ_ERR_INPUT, "no spec"), NULL;
  if (hz_spec_check_required(s, err)) return NULL;
  struct hz_compiler c;
  memset(&c, 0, sizeof c);
  c.err = err;
  hz_model* m = calloc(1, sizeof *m);
  if (!m) {
    hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    return NULL;
  }
  c.m = m;
  m->name = hzu_strdup(s->name);
  m->path = hzu_strdup(s->path);
  m->nelem = s->nelem;
  size_t ne = (size_t)(s->nelem ? s->nelem : 1);
  m->elem_type = calloc(ne, sizeof *m->elem_type);
  m->elem_name = calloc(ne, sizeof *m->elem_name);
  m->elem_src = calloc(ne, sizeof *m->elem_src);
  m->elem_impl = calloc(ne, sizeof *m->elem_impl);
  int** iarr[] = {&m->elem_locadr, &m->elem_locnum, &m->elem_conadr,  &m->elem_connum,
                  &m->elem_outadr, &m->elem_outnum, &m->elem_workadr, &m->elem_slotadr,
                  &m->elem_zadr,   &m->elem_znum,   &m->elem_zslotadr, &c.pairadr,
                  &c.pairnum};
  m->warning = calloc(HZ_NWARN, sizeof *m->warning);
  int oom = !m->name || !m->path || !m->elem_type || !m->elem_name || !m->elem_src ||
            !m->elem_impl || !m->warning;
  for (size_t k = 0; k < sizeof iarr / sizeof *iarr; k++) {
    *iarr[k] = calloc(ne, sizeof(int));
    oom |= !*iarr[k];
  }
  if (oom) {
    hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto fail;
  }
  hzu_map enames = {0};
  for (int i = 0; i < s->nelem; i++) {
    m->elem_type[i] = s->elem[i].type;
    m->elem_name[i] = hzu_strdup(s->elem[i].name);
    m->elem_src[i] = hzu_strdup(s->elem[i].src);
    if (hzu_map_get(&enames, s->elem[i].name) >= 0) {
      hzu_error(err, HZ_ERR_INPUT, "%s: element name '%s' is used twice", s->elem[i].src,
                s->elem[i].name);
      hzu_map_free(&enames);
      goto fail;
    }
    hzu_map_put(&enames, m->elem_name[i], i);
  }
  hzu_map_free(&enames);

  for (int pass = 0; pass < 2; pass++)
    for (int i = 0; i < s->nelem; i++) {
      int creates = (s->elem[i].type->flags & HZE_TYPE_CREATES_DOFS) != 0;
      if (creates != (pass == 0)) continue;
      if (compile_element(&c, &s->elem[i], i)) goto fail;
    }
  if (m->ndof == 0) {
    hzu_error(err, HZ_ERR_INPUT, "%s: the model declares no DOF (add a body)",
              *s->path ? s->path : s->name);
    goto fail;
  }
  m->zadr = 2 * m->ndof;
  m->lamadr = m->zadr + m->nzstate;
  m->nstate = m->lamadr + m->ncon;
  m->dof_invmass = malloc((size_t)m->ndof * sizeof *m->dof_invmass);
  m->q0 = calloc((size_t)m->ndof, sizeof *m->q0);
  m->v0 = calloc((size_t)m->ndof, sizeof *m->v0);
  if (!m->dof_invmass || !m->q0 || !m->v0) {
    hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto fail;
  }
  for (int j = 0; j < m->ndof; j++) m->dof_invmass[j] = 1.0 / m->dof_mass[j];
  for (int k = 0; k < s->ninit; k++) {
    const hz_spec_init* in = &s->init[k];
    int j = hzu_map_get(&c.dofmap, in->dof);
    if (j < 0) {
      hzu_error(err, HZ_ERR_INPUT, "%s: initial: no DOF named '%s'", in->src, in->dof);
      goto fail;
    }
    if (in->has_q) m->q0[j] = in->q;
    if (in->has_v) m->v0[j] = in->v;
  }
  if (resolve_channels(s, m, &c, err)) goto fail;
  if (copy_params(s, m)) {
    hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto fail;
  }
  if (build_pattern(m, &c, err)) goto fail;
  m->t_end = s->t_end;
  m->settle = s->settle;
  m->fs = s->fs;
  m->start = s->start;
  free_compiler(&c);
  return m;
fail:
  free_compiler(&c);
  hz_model_free(m);
  return NULL;
}

void hz_model_free(hz_model* m) {
  if (!m) return;
  for (int i = 0; i < m->nelem; i++) {
    if (m->elem_impl && m->elem_impl[i] && m->elem_type[i]->destroy)
      m->elem_type[i]->destroy(m->elem_impl[i]);
    if (m->elem_name) free(m->elem_name[i]);
    if (m->elem_src) free(m->elem_src[i]);
  }
  for (int j = 0; j < m->ndof; j++) free(m->dof_name[j]);
  for (int k = 0; k < m->nzstate; k++) {
    free(m->z_name[k]);
    free(m->z_unit[k]);
  }
  for (int k = 0; k < m->nout; k++) {
    free(m->out_name[k]);
    free(m->out_unit[k]);
  }
  for (int k = 0; k < m->nchan; k++) {
    free(m->chan_name[k]);
    free(m->chan_unit[k]);
  }
  for (int k = 0; k < m->nparam; k++) {
    free(m->param[k].name);
    free(m->param[k].value);
    free(m->param[k].fallback);
    free(m->param[k].unit);
    free(m->param[k].doc);
    free(m->param[k].choices);
  }
  void* arrays[] = {m->name, m->path, m->dof_name, m->dof_kind, m->dof_mass, m->dof_invmass,
                    m->dof_elem, m->q0, m->v0, m->elem_type, m->elem_name, m->elem_src,
                    m->elem_impl, m->elem_locadr, m->elem_locnum, m->elem_conadr,
                    m->elem_connum, m->elem_outadr, m->elem_outnum, m->elem_workadr,
                    m->elem_slotadr, m->loc_dof, m->loc_forced, m->out_name, m->out_unit,
                    m->colptr, m->rowval, m->diag_slot, m->qv_slot, m->slot_q, m->slot_v,
                    m->chan_name, m->chan_unit, m->chan_kind, m->chan_index, m->param,
                    m->elem_zadr, m->elem_znum, m->elem_zslotadr, m->z_name, m->z_unit,
                    m->z_elem, m->z0, m->z_scale, m->zslot, m->warning};
  for (size_t k = 0; k < sizeof arrays / sizeof *arrays; k++) free(arrays[k]);
  free(m);
}
