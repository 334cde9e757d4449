/*
 * sidecar.c — the YAML file written next to every data file (libyaml emitter).  It records what
 * is needed to understand and to repeat the run: the model, every declared parameter's value,
 * the solver settings, the statistics, the channels and each element's metadata (e.g. the
 * characteristic frequencies of bearings and meshes at the run's mean speed).
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "hertz_io.h"
#include "internal.h"
#include "yaml_doc.h"

const char* hz_kind_name(hz_state_kind k) {
  static const char* names[HZ_NKIND] = {"displacement", "angle", "velocity", "angular_velocity",
                                        "multiplier"};
  return ((int)k >= 0 && k < HZ_NKIND) ? names[k] : "element"; /* HZ_KIND_ELEMENT */
}

typedef struct em {
  yaml_emitter_t e;
  int bad;
} em;

static void ev(em* y, yaml_event_t* event) {
  if (!y->bad && !yaml_emitter_emit(&y->e, event)) y->bad = 1;
}

/* A plain scalar when it reads back as the same string, quoted otherwise. */
static void str(em* y, const char* s) {
  yaml_event_t event;
  int plain = *s && (isalpha((unsigned char)*s) || *s == '_' || *s == '/' || *s == '.');
  static const char* special[] = {"true", "false", "yes", "no", "on", "off", "null", "y", "n", "~"};
  for (size_t i = 0; i < sizeof special / sizeof *special; i++)
    if (strcasecmp(s, special[i]) == 0) plain = 0;
  yaml_scalar_event_initialize(&event, NULL, NULL, (yaml_char_t*)s, (int)strlen(s), plain, !plain,
                               plain ? YAML_PLAIN_SCALAR_STYLE : YAML_SINGLE_QUOTED_SCALAR_STYLE);
  ev(y, &event);
}

static void raw(em* y, const char* s) {
  yaml_event_t event;
  yaml_scalar_event_initialize(&event, NULL, NULL, (yaml_char_t*)s, (int)strlen(s), 1, 0,
                               YAML_PLAIN_SCALAR_STYLE);
  ev(y, &event);
}

static void num(em* y, double v) {
  char b[40];
  if (isnan(v)) snprintf(b, sizeof b, ".nan");
  else if (isinf(v)) snprintf(b, sizeof b, v > 0 ? ".inf" : "-.inf");
  else hzu_fmt_double(v, b, sizeof b);
  raw(y, b);
}

static void integer(em* y, long v) {
  char b[32];
  snprintf(b, sizeof b, "%ld", v);
  raw(y, b);
}

static void map_begin(em* y, int flow) {
  yaml_event_t event;
  yaml_mapping_start_event_initialize(&event, NULL, NULL, 1,
                                      flow ? YAML_FLOW_MAPPING_STYLE : YAML_BLOCK_MAPPING_STYLE);
  ev(y, &event);
}
static void map_end(em* y) {
  yaml_event_t event;
  yaml_mapping_end_event_initialize(&event);
  ev(y, &event);
}
static void seq_begin(em* y, int flow) {
  yaml_event_t event;
  yaml_sequence_start_event_initialize(&event, NULL, NULL, 1,
                                       flow ? YAML_FLOW_SEQUENCE_STYLE : YAML_BLOCK_SEQUENCE_STYLE);
  ev(y, &event);
}
static void seq_end(em* y) {
  yaml_event_t event;
  yaml_sequence_end_event_initialize(&event);
  ev(y, &event);
}

static void kv_str(em* y, const char* k, const char* v) { str(y, k), str(y, v); }
static void kv_num(em* y, const char* k, double v) { str(y, k), num(y, v); }
static void kv_int(em* y, const char* k, long v) { str(y, k), integer(y, v); }

/* element metadata arrives element by element; group it under the element's name */
typedef struct meta_ctx {
  em* y;
  const char* open; /* element whose mapping is open */
} meta_ctx;

static void meta_cb(void* user, const char* elem, const char* key, const char* text, double value,
                    const char* unit) {
  meta_ctx* c = user;
  if (!c->open || strcmp(c->open, elem) != 0) {
    if (c->open) map_end(c->y), map_end(c->y);
    str(c->y, elem);
    map_begin(c->y, 0);
    str(c->y, "metadata");
    map_begin(c->y, 0);
    c->open = elem;
  }
  str(c->y, key);
  if (text) {
    str(c->y, text);
  } else if (unit && *unit) {
    map_begin(c->y, 1);
    kv_num(c->y, "value", value);
    kv_str(c->y, "unit", unit);
    map_end(c->y);
  } else {
    num(c->y, value);
  }
}

/* The element whose outputs hold global output o: the one with elem_outadr <= o < elem_outadr +
 * elem_outnum.  The elements that create DOFs compile first (compile.c), so the output blocks are
 * not in element order: the last block that starts at or before o can belong to a body compiled
 * later with no outputs of its own.  -1 when none owns it. */
static int output_owner(const hz_model* m, int o) {
  for (int e = 0; e < m->nelem; e++)
    if (m->elem_outadr[e] <= o && o < m->elem_outadr[e] + m->elem_outnum[e]) return e;
  return -1;
}

static const char* param_value_raw(const hz_model_param* p) { return p->value; }

int hz_write_sidecar(const char* path, const char* data_file, hz_format fmt, const hz_model* m,
                     const hz_options* o, const hz_data* d, hz_error* err) {
  FILE* f = fopen(path, "wb");
  if (!f) return hzu_error(err, HZ_ERR_IO, "%s: cannot write the sidecar", path);
  em y;
  memset(&y, 0, sizeof y);
  yaml_emitter_initialize(&y.e);
  yaml_emitter_set_output_file(&y.e, f);
  yaml_emitter_set_unicode(&y.e, 1);
  yaml_emitter_set_width(&y.e, 100);
  yaml_event_t event;
  yaml_stream_start_event_initialize(&event, YAML_UTF8_ENCODING);
  ev(&y, &event);
  yaml_document_start_event_initialize(&event, NULL, NULL, NULL, 1);
  ev(&y, &event);
  map_begin(&y, 0);
  kv_str(&y, "hertz", HZ_VERSION);
  str(&y, "model");
  map_begin(&y, 0);
  kv_str(&y, "name", m->name);
  kv_str(&y, "file", m->path);
  char* abs = *m->path ? realpath(m->path, NULL) : NULL;
  if (abs) kv_str(&y, "abspath", abs);
  free(abs);
  kv_int(&y, "dofs", m->ndof);
  kv_int(&y, "states", m->nstate);
  kv_int(&y, "elements", m->nelem);
  map_end(&y);

  str(&y, "data");
  map_begin(&y, 0);
  kv_str(&y, "file", data_file);
  kv_str(&y, "format", fmt == HZ_FORMAT_NPY ? "npy" : "csv");
  kv_int(&y, "samples", d->stats.samples);
  kv_num(&y, "fs", o->fs);
  kv_num(&y, "t_start", o->settle);
  str(&y, "columns");
  seq_begin(&y, 1);
  str(&y, "t");
  for (int k = 0; k < m->nchan; k++) str(&y, m->chan_name[k]);
  seq_end(&y);
  map_end(&y);

  static const char* kinds[] = {"displacement", "velocity", "acceleration", "element", "energy"};
  str(&y, "channels");
  seq_begin(&y, 0);
  for (int k = 0; k < m->nchan; k++) {
    map_begin(&y, 1);
    kv_str(&y, "name", m->chan_name[k]);
    kv_str(&y, "unit", m->chan_unit[k]);
    kv_str(&y, "kind", kinds[m->chan_kind[k]]);
    if (m->chan_kind[k] == HZ_CHAN_ENERGY) {
      kv_str(&y, "source", "model");
    } else if (m->chan_kind[k] == HZ_CHAN_ELEMENT) {
      int e = output_owner(m, m->chan_index[k]);
      kv_str(&y, "source", e >= 0 ? m->elem_name[e] : "?");
    } else {
      kv_str(&y, "source", m->dof_name[m->chan_index[k]]);
    }
    map_end(&y);
  }
  seq_end(&y);

  /* parameters: name -> value, readable back as --set NAME=VALUE */
  str(&y, "parameters");
  map_begin(&y, 0);
  for (int i = 0; i < m->nparam; i++) {
    const hz_model_param* p = &m->param[i];
    str(&y, p->name);
    if (p->type == HZ_PARAM_STRING) str(&y, p->value);
    else raw(&y, param_value_raw(p));
  }
  map_end(&y);
  str(&y, "parameter_info");
  map_begin(&y, 0);
  for (int i = 0; i < m->nparam; i++) {
    const hz_model_param* p = &m->param[i];
    str(&y, p->name);
    map_begin(&y, 1);
    kv_str(&y, "default", p->fallback);
    if (*p->unit) kv_str(&y, "unit", p->unit);
    str(&y, "overridden");
    raw(&y, p->overridden ? "true" : "false");
    map_end(&y);
  }
  map_end(&y);

  str(&y, "solver");
  map_begin(&y, 0);
  kv_str(&y, "integrator", hz_solver_name(o->solver));
  kv_str(&y, "method", hz_solver_label(o->solver));
  kv_str(&y, "linear_solver",
         (hz_solver_flags(o->solver) & HZ_SOLVER_LINSOL) ? hz_linsol_name(o->linsol) : "none");
  kv_str(&y, "jacobian", o->fd_jacobian && o->linsol == HZ_DENSE ? "finite-difference" : "analytic");
  kv_num(&y, "rtol", o->rtol);
  str(&y, "atol");
  map_begin(&y, 1);
  for (int k = 0; k < HZ_NKIND; k++)
    kv_num(&y, hz_kind_name((hz_state_kind)k),
           o->atol[k] > 0 ? o->atol[k] : o->rtol * hz_atol_scale((hz_state_kind)k));
  map_end(&y);
  kv_num(&y, "t_end", o->t_end);
  kv_num(&y, "settle", o->settle);
  kv_num(&y, "fs", o->fs);
  kv_str(&y, "start", o->start == HZ_START_STATIC ? "static" : "initial");
  kv_int(&y, "max_steps", o->max_steps);
  kv_int(&y, "jacobian_nonzeros", m->nnz);
  map_end(&y);

  const hz_stats* s = &d->stats;
  str(&y, "stats");
  map_begin(&y, 0);
  kv_int(&y, "steps", s->steps);
  kv_int(&y, "rhs_evals", s->rhs_evals);
  kv_int(&y, "jac_evals", s->jac_evals);
  kv_int(&y, "lin_setups", s->lin_setups);
  kv_int(&y, "lin_solves", s->lin_solves);
  kv_int(&y, "nonlin_iters", s->nonlin_iters);
  kv_int(&y, "err_test_fails", s->err_test_fails);
  kv_int(&y, "nonlin_conv_fails", s->nonlin_conv_fails);
  kv_num(&y, "last_step", s->last_step);
  kv_num(&y, "wall_s", s->wall_s);
  kv_num(&y, "start_s", s->start_s);
  /* recovery from failed steps (engine/solve/solve.c): how often, from when, and whether IDA
   * finished the run */
  kv_int(&y, "recoveries", s->recoveries);
  if (s->recoveries) {
    kv_num(&y, "recovery_t", s->recovery_t);
    kv_str(&y, "recovery", s->fallback ? "restarts, then ida" : "restarts");
    if (s->fallback) kv_num(&y, "fallback_t", s->fallback_t);
  }
  map_end(&y);

  str(&y, "elements");
  map_begin(&y, 0);
  meta_ctx mc = {&y, NULL};
  hz_model_metadata(m, d->vmean, meta_cb, &mc);
  if (mc.open) map_end(&y), map_end(&y);
  map_end(&y);

  map_end(&y);
  yaml_document_end_event_initialize(&event, 1);
  ev(&y, &event);
  yaml_stream_end_event_initialize(&event);
  ev(&y, &event);
  yaml_emitter_flush(&y.e);
  yaml_emitter_delete(&y.e);
  int bad = y.bad || ferror(f);
  if (fclose(f) || bad) return hzu_error(err, HZ_ERR_IO, "%s: writing the sidecar failed", path);
  return 0;
}

/* ---- reading a sidecar back ----------------------------------------------------------------- */

typedef struct rd {
  yaml_document_t doc;
  const char* path;
  hz_error* err;
} rd;

static const char* node_kind(const yaml_node_t* n) {
  return n->type == YAML_SEQUENCE_NODE ? "a list" : n->type == YAML_MAPPING_NODE ? "a mapping" : "empty";
}

static int wrong_type(rd* r, const yaml_node_t* n, const char* key, const char* want) {
  return hzu_error(r->err, HZ_ERR_INPUT, "%s:%zu: %s must be %s, got %s", r->path,
                   n->start_mark.line + 1, key, want, node_kind(n));
}

/* The scalar under `key` of `map` (NULL if absent); a non-scalar there is an error. */
static int get_text(rd* r, yaml_node_t* map, const char* section, const char* key, const char** out) {
  *out = NULL;
  yaml_node_t* n = hz_yaml_get(&r->doc, map, key);
  if (!n) return 0;
  if (n->type != YAML_SCALAR_NODE) {
    char full[128];
    snprintf(full, sizeof full, "%s%s%s", section ? section : "", section ? "." : "", key);
    return wrong_type(r, n, full, "a value");
  }
  *out = (const char*)n->data.scalar.value;
  return 0;
}

static int get_dup(rd* r, yaml_node_t* map, const char* section, const char* key, char** out) {
  const char* s;
  if (get_text(r, map, section, key, &s)) return 1;
  if (s && !(*out = hzu_strdup(s))) return hzu_error(r->err, HZ_ERR_MEMORY, "out of memory");
  return 0;
}

/* A number as the writer emits it (num(): shortest round trip, .nan, .inf, -.inf). */
static int yaml_number(const char* s, double* out) {
  if (strcmp(s, ".nan") == 0) return *out = NAN, 1;
  if (strcmp(s, ".inf") == 0) return *out = INFINITY, 1;
  if (strcmp(s, "-.inf") == 0) return *out = -INFINITY, 1;
  char* end;
  *out = strtod(s, &end);
  return end != s && !*end;
}

static int get_num(rd* r, yaml_node_t* map, const char* section, const char* key, double* out) {
  const char* s;
  if (get_text(r, map, section, key, &s)) return 1;
  if (!s) return 0;
  double v;
  if (!yaml_number(s, &v))
    return hzu_error(r->err, HZ_ERR_INPUT, "%s:%zu: %s.%s must be a number, got '%s'", r->path,
                     hz_yaml_get(&r->doc, map, key)->start_mark.line + 1, section, key, s);
  *out = v;
  return 0;
}

/* A mapping under `key` of the root (NULL if absent); another type there is an error. */
static int get_map(rd* r, yaml_node_t* root, const char* key, yaml_node_t** out) {
  *out = hz_yaml_get(&r->doc, root, key);
  if (*out && (*out)->type != YAML_MAPPING_NODE) return wrong_type(r, *out, key, "a mapping");
  return 0;
}

static int add_fact(rd* r, hz_sidecar* s, int* cap, const char* elem, const char* key,
                    const char* text, double value, const char* unit) {
  if (hzu_reserve(&s->fact, cap, s->nfact + 1, sizeof *s->fact))
    return hzu_error(r->err, HZ_ERR_MEMORY, "out of memory");
  hz_sidecar_fact* f = &s->fact[s->nfact++];
  f->elem = hzu_strdup(elem);
  f->key = hzu_strdup(key);
  f->text = text ? hzu_strdup(text) : NULL;
  f->value = value;
  f->unit = hzu_strdup(unit ? unit : "");
  if (!f->elem || !f->key || !f->unit || (text && !f->text)) return hzu_error(r->err, HZ_ERR_MEMORY, "out of memory");
  return 0;
}

static int read_facts(rd* r, yaml_node_t* elements, hz_sidecar* s) {
  int cap = 0;
  for (yaml_node_pair_t* e = elements->data.mapping.pairs.start; e < elements->data.mapping.pairs.top; e++) {
    yaml_node_t* ek = yaml_document_get_node(&r->doc, e->key);
    yaml_node_t* ev_ = yaml_document_get_node(&r->doc, e->value);
    const char* en = hz_yaml_scalar(ek);
    if (!en) return wrong_type(r, ek, "an element name in elements", "a name");
    if (ev_->type != YAML_MAPPING_NODE) return wrong_type(r, ev_, "elements.<name>", "a mapping");
    yaml_node_t* meta = hz_yaml_get(&r->doc, ev_, "metadata");
    if (!meta) continue;
    if (meta->type != YAML_MAPPING_NODE) return wrong_type(r, meta, "elements.<name>.metadata", "a mapping");
    for (yaml_node_pair_t* kv = meta->data.mapping.pairs.start; kv < meta->data.mapping.pairs.top; kv++) {
      yaml_node_t* k = yaml_document_get_node(&r->doc, kv->key);
      yaml_node_t* v = yaml_document_get_node(&r->doc, kv->value);
      const char* ks = hz_yaml_scalar(k);
      if (!ks) return wrong_type(r, k, "a metadata key", "a name");
      if (v->type == YAML_SCALAR_NODE) {
        const char* t = (const char*)v->data.scalar.value;
        double x;
        /* the writer quotes text that could read as something else: a plain number is a number */
        int is_num = v->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && yaml_number(t, &x);
        if (add_fact(r, s, &cap, en, ks, is_num ? NULL : t, is_num ? x : 0, "")) return 1;
      } else if (v->type == YAML_MAPPING_NODE) {
        double x = NAN;
        const char* unit;
        if (get_num(r, v, ks, "value", &x) || get_text(r, v, ks, "unit", &unit)) return 1;
        if (add_fact(r, s, &cap, en, ks, NULL, x, unit)) return 1;
      } else {
        return wrong_type(r, v, ks, "a value or {value, unit}");
      }
    }
  }
  return 0;
}

static int read_root(rd* r, yaml_node_t* root, hz_sidecar* s) {
  if (!root || root->type != YAML_MAPPING_NODE)
    return hzu_error(r->err, HZ_ERR_INPUT, "%s: not a hertz sidecar (not a mapping)", r->path);
  yaml_node_t *model, *data, *params, *solver, *elements;
  if (get_dup(r, root, NULL, "hertz", &s->hertz) || get_map(r, root, "model", &model) ||
      get_map(r, root, "data", &data) || get_map(r, root, "parameters", &params) ||
      get_map(r, root, "solver", &solver) || get_map(r, root, "elements", &elements))
    return 1;
  if (model && (get_dup(r, model, "model", "name", &s->model_name) ||
                get_dup(r, model, "model", "file", &s->model_file) ||
                get_dup(r, model, "model", "abspath", &s->model_abspath)))
    return 1;
  if (data) {
    if (get_dup(r, data, "data", "file", &s->data_file) || get_dup(r, data, "data", "format", &s->data_format))
      return 1;
    yaml_node_t* cols = hz_yaml_get(&r->doc, data, "columns");
    if (cols && cols->type != YAML_SEQUENCE_NODE) return wrong_type(r, cols, "data.columns", "a list");
    if (cols) {
      int n = (int)(cols->data.sequence.items.top - cols->data.sequence.items.start);
      s->column = calloc((size_t)(n ? n : 1), sizeof *s->column);
      if (!s->column) return hzu_error(r->err, HZ_ERR_MEMORY, "out of memory");
      for (yaml_node_item_t* it = cols->data.sequence.items.start; it < cols->data.sequence.items.top; it++) {
        yaml_node_t* c = yaml_document_get_node(&r->doc, *it);
        if (!hz_yaml_scalar(c)) return wrong_type(r, c, "data.columns[]", "a name");
        if (!(s->column[s->ncolumn++] = hzu_strdup(hz_yaml_scalar(c))))
          return hzu_error(r->err, HZ_ERR_MEMORY, "out of memory");
      }
    }
  }
  if (params) {
    s->has_parameters = 1;
    int n = (int)(params->data.mapping.pairs.top - params->data.mapping.pairs.start);
    s->param_name = calloc((size_t)(n ? n : 1), sizeof *s->param_name);
    s->param_value = calloc((size_t)(n ? n : 1), sizeof *s->param_value);
    if (!s->param_name || !s->param_value) return hzu_error(r->err, HZ_ERR_MEMORY, "out of memory");
    for (yaml_node_pair_t* kv = params->data.mapping.pairs.start; kv < params->data.mapping.pairs.top; kv++) {
      yaml_node_t* k = yaml_document_get_node(&r->doc, kv->key);
      yaml_node_t* v = yaml_document_get_node(&r->doc, kv->value);
      if (!hz_yaml_scalar(k)) return wrong_type(r, k, "a parameter name", "a name");
      if (!hz_yaml_scalar(v)) {
        char full[160];
        snprintf(full, sizeof full, "parameters.%.140s", hz_yaml_scalar(k));
        return wrong_type(r, v, full, "a value");
      }
      s->param_name[s->nparam] = hzu_strdup(hz_yaml_scalar(k));
      s->param_value[s->nparam] = hzu_strdup(hz_yaml_scalar(v));
      if (!s->param_name[s->nparam] || !s->param_value[s->nparam++])
        return hzu_error(r->err, HZ_ERR_MEMORY, "out of memory");
    }
  }
  if (solver) {
    s->has_solver = 1;
    double ms = NAN;
    if (get_dup(r, solver, "solver", "integrator", &s->integrator) ||
        get_dup(r, solver, "solver", "linear_solver", &s->linear_solver) ||
        get_dup(r, solver, "solver", "jacobian", &s->jacobian) ||
        get_dup(r, solver, "solver", "start", &s->start) ||
        get_num(r, solver, "solver", "rtol", &s->rtol) || get_num(r, solver, "solver", "t_end", &s->t_end) ||
        get_num(r, solver, "solver", "settle", &s->settle) || get_num(r, solver, "solver", "fs", &s->fs) ||
        get_num(r, solver, "solver", "max_steps", &ms))
      return 1;
    if (!isnan(ms) && hzu_to_long(ms, 1, 1L << 53, &s->max_steps)) /* an untrusted double */
      return hzu_error(r->err, HZ_ERR_INPUT, "%s: solver.max_steps must be a whole number >= 1, got %g",
                       s->path ? s->path : "sidecar", ms);
    yaml_node_t* atol = hz_yaml_get(&r->doc, solver, "atol");
    if (atol && atol->type != YAML_MAPPING_NODE) return wrong_type(r, atol, "solver.atol", "a mapping");
    for (int k = 0; atol && k < HZ_NKIND; k++)
      if (get_num(r, atol, "solver.atol", hz_kind_name((hz_state_kind)k), &s->atol[k])) return 1;
  }
  return elements ? read_facts(r, elements, s) : 0;
}

int hz_sidecar_read(const char* path, hz_sidecar* s, hz_error* err) {
  memset(s, 0, sizeof *s);
  s->rtol = s->t_end = s->settle = s->fs = NAN;
  s->max_steps = -1;
  FILE* f = fopen(path, "rb");
  if (!f) return hzu_error(err, HZ_ERR_IO, "%s: cannot open", path);
  s->path = hzu_strdup(path);
  yaml_parser_t p;
  rd r = {.path = path, .err = err};
  yaml_parser_initialize(&p);
  yaml_parser_set_input_file(&p, f);
  int rc;
  if (!yaml_parser_load(&p, &r.doc)) {
    rc = hzu_error(err, HZ_ERR_INPUT, "%s: not YAML (line %zu: %s)", path, p.problem_mark.line + 1,
                   p.problem ? p.problem : "?");
  } else {
    rc = read_root(&r, yaml_document_get_root_node(&r.doc), s) ? (err && err->code ? err->code : HZ_ERR_INPUT) : 0;
    yaml_document_delete(&r.doc);
  }
  yaml_parser_delete(&p);
  fclose(f);
  if (rc) hz_sidecar_free(s);
  return rc;
}

void hz_sidecar_free(hz_sidecar* s) {
  for (int i = 0; i < s->nparam; i++) free(s->param_name[i]), free(s->param_value[i]);
  for (int i = 0; i < s->ncolumn; i++) free(s->column[i]);
  for (int i = 0; i < s->nfact; i++)
    free(s->fact[i].elem), free(s->fact[i].key), free(s->fact[i].text), free(s->fact[i].unit);
  free(s->param_name), free(s->param_value), free(s->column), free(s->fact);
  free(s->path), free(s->hertz), free(s->model_name), free(s->model_file), free(s->model_abspath);
  free(s->data_file), free(s->data_format), free(s->integrator), free(s->linear_solver), free(s->jacobian), free(s->start);
  memset(s, 0, sizeof *s);
}

const char* hz_sidecar_param(const hz_sidecar* s, const char* name) {
  for (int i = 0; i < s->nparam; i++)
    if (strcmp(s->param_name[i], name) == 0) return s->param_value[i];
  return NULL;
}
