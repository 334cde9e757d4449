/*
 * sweep.c — reading a sweep file (libyaml document API, so every error names line:column and the
 * key) and expanding it into cases.  See hertz_sweep.h for the schema.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <yaml.h>

#include "hertz_io.h"
#include "hertz_sweep.h"
#include "internal.h"
#include "yaml_doc.h"

/* ---- random numbers ----------------------------------------------------------------------- */

/* the dataset's names for the engine's one generator (hze_rng_*, engine/core/util.c) */
uint64_t hz_rng_next(uint64_t* x) { return hze_rng_next(x); }

double hz_rng_uniform(uint64_t* x) { return hze_rng_uniform(x); }

double hz_rng_normal(uint64_t* x) {
  double u = hz_rng_uniform(x), v = hz_rng_uniform(x);
  return sqrt(-2.0 * log(1.0 - u)) * cos(2.0 * M_PI * v);
}

uint64_t hz_rng_seed(uint64_t seed, const char* tag, uint64_t k) { return hze_rng_seed(seed, tag, k); }

/* ---- parsing ------------------------------------------------------------------------------ */

typedef struct parse {
  yaml_document_t doc;
  const char* path;     /* the name in messages */
  const char* base_dir; /* the model path is relative to it (NULL: the current folder) */
  hz_error* err;
} parse;

static int fail_at(parse* p, yaml_node_t* n, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail_at(parse* p, yaml_node_t* n, const char* fmt, ...) {
  char msg[700];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return hzu_error(p->err, HZ_ERR_INPUT, "%s:%zu:%zu: %s", p->path, n ? n->start_mark.line + 1 : 0,
                   n ? n->start_mark.column + 1 : 0, msg);
}

static const char* scalar(yaml_node_t* n) { return hz_yaml_scalar(n); }

static int number(parse* p, yaml_node_t* n, const char* what, double* out) {
  const char* s = scalar(n);
  char* end = NULL;
  errno = 0;
  double v = s ? strtod(s, &end) : 0;
  if (!s || end == s || *end || errno == ERANGE || !isfinite(v))
    return fail_at(p, n, "%s must be a number, got '%s'", what, s ? s : "(not a scalar)");
  *out = v;
  return 0;
}

static int check_keys(parse* p, yaml_node_t* map, const char* what, const char* const* keys) {
  if (!map || map->type != YAML_MAPPING_NODE) return fail_at(p, map, "%s must be a mapping", what);
  char* known = NULL;
  yaml_node_t* k = hz_yaml_unknown_key(&p->doc, map, keys, &known);
  if (!k) return 0;
  const char* ks = scalar(k);
  int rc = fail_at(p, k, "unknown key '%s' in %s (known: %s)", ks ? ks : "?", what, known ? known : "");
  free(known);
  return rc;
}

static char* fmt_num(double v) {
  char b[40];
  return hzu_strdup(hzu_fmt_double(v, b, sizeof b));
}

static int push_value(hz_sweep_axis* a, int* cap, char* v) {
  if (!v || hzu_reserve(&a->values, cap, a->n + 1, sizeof *a->values)) return -1;
  a->values[a->n++] = v;
  return 0;
}

#define MAX_AXIS_VALUES 100000

/* an axis: a list, or {range|linspace|uniform|normal|loguniform: [...], count: n} */
static int parse_axis(parse* p, yaml_node_t* key, yaml_node_t* val, hz_sweep_axis* a, uint64_t seed) {
  int cap = 0;
  a->name = hzu_strdup(scalar(key));
  a->line = (int)key->start_mark.line + 1;
  a->col = (int)key->start_mark.column + 1;
  if (val->type == YAML_SEQUENCE_NODE) {
    for (yaml_node_item_t* it = val->data.sequence.items.start; it < val->data.sequence.items.top; it++) {
      const char* s = scalar(yaml_document_get_node(&p->doc, *it));
      if (!s) return fail_at(p, val, "axis '%s': values must be scalars", a->name);
      if (push_value(a, &cap, hzu_strdup(s))) return hzu_error(p->err, HZ_ERR_MEMORY, "out of memory");
    }
    if (!a->n) return fail_at(p, val, "axis '%s' has no values", a->name);
    return 0;
  }
  if (val->type == YAML_SCALAR_NODE) return push_value(a, &cap, hzu_strdup(scalar(val)));
  static const char* keys[] = {"range", "linspace", "uniform", "normal", "loguniform", "count", NULL};
  if (check_keys(p, val, "an axis", keys)) return 1;
  yaml_node_t* count = hz_yaml_get(&p->doc, val, "count");
  double nd = 0;
  if (count && number(p, count, "count", &nd)) return 1;
  const char* kinds[5] = {"range", "linspace", "uniform", "normal", "loguniform"};
  int kind = -1;
  yaml_node_t* args = NULL;
  for (int i = 0; i < 5; i++) {
    yaml_node_t* v = hz_yaml_get(&p->doc, val, kinds[i]);
    if (v && kind >= 0) return fail_at(p, v, "axis '%s': give one of range, linspace, uniform, normal, loguniform", a->name);
    if (v) kind = i, args = v;
  }
  if (kind < 0) return fail_at(p, val, "axis '%s': give a list, or one of range, linspace, uniform, normal, loguniform", a->name);
  int want = kind == 0 ? 3 : kind == 1 ? 3 : 2;
  double x[3] = {0, 0, 0};
  int nx = 0;
  if (args->type != YAML_SEQUENCE_NODE)
    return fail_at(p, args, "axis '%s': %s takes a list of %d numbers", a->name, kinds[kind], want);
  for (yaml_node_item_t* it = args->data.sequence.items.start; it < args->data.sequence.items.top; it++) {
    if (nx == 3) return fail_at(p, args, "axis '%s': %s takes %d numbers", a->name, kinds[kind], want);
    if (number(p, yaml_document_get_node(&p->doc, *it), kinds[kind], &x[nx++])) return 1;
  }
  if (nx != want) return fail_at(p, args, "axis '%s': %s takes %d numbers, got %d", a->name, kinds[kind], want, nx);
  if (kind == 0) { /* range: start, stop, step (stop included) */
    if (x[2] == 0) return fail_at(p, args, "axis '%s': range step is 0", a->name);
    if ((x[1] - x[0]) * x[2] < 0) return fail_at(p, args, "axis '%s': range step %g never reaches %g from %g", a->name, x[2], x[1], x[0]);
    double steps = floor((x[1] - x[0]) / x[2] + 1e-9);
    if (steps + 1 > MAX_AXIS_VALUES) return fail_at(p, args, "axis '%s': %g values is too many", a->name, steps + 1);
    for (long i = 0; i <= (long)steps; i++)
      if (push_value(a, &cap, fmt_num(x[0] + (double)i * x[2]))) return hzu_error(p->err, HZ_ERR_MEMORY, "out of memory");
    return 0;
  }
  if (kind == 1) {
    long n = 0;
    if (hzu_to_long(x[2], 1, MAX_AXIS_VALUES, &n)) return fail_at(p, args, "axis '%s': linspace needs a count >= 1", a->name);
    for (long i = 0; i < n; i++)
      if (push_value(a, &cap, fmt_num(n == 1 ? x[0] : x[0] + (x[1] - x[0]) * (double)i / (double)(n - 1))))
        return hzu_error(p->err, HZ_ERR_MEMORY, "out of memory");
    return 0;
  }
  long n = 0;
  if (!count || hzu_to_long(nd, 1, MAX_AXIS_VALUES, &n))
    return fail_at(p, count ? count : val, "axis '%s': %s needs 'count' (a whole number from 1 to %d)", a->name, kinds[kind], MAX_AXIS_VALUES);
  if (kind == 2 && !(x[1] > x[0])) return fail_at(p, args, "axis '%s': uniform needs low < high", a->name);
  if (kind == 3 && !(x[1] > 0)) return fail_at(p, args, "axis '%s': normal needs sigma > 0", a->name);
  if (kind == 4 && !(x[0] > 0 && x[1] > x[0])) return fail_at(p, args, "axis '%s': loguniform needs 0 < low < high", a->name);
  uint64_t st = hz_rng_seed(seed, a->name, 0);
  for (long i = 0; i < n; i++) {
    double u = hz_rng_uniform(&st), v;
    if (kind == 2) v = x[0] + (x[1] - x[0]) * u;
    else if (kind == 3) v = x[0] + x[1] * hz_rng_normal(&st);
    else v = exp(log(x[0]) + (log(x[1]) - log(x[0])) * u);
    if (push_value(a, &cap, fmt_num(v))) return hzu_error(p->err, HZ_ERR_MEMORY, "out of memory");
  }
  return 0;
}

static int str_list(parse* p, yaml_node_t* n, const char* what, char*** out, int* count) {
  if (n->type == YAML_SCALAR_NODE) {
    *out = calloc(1, sizeof **out);
    (*out)[0] = hzu_strdup(scalar(n));
    *count = 1;
    return 0;
  }
  if (n->type != YAML_SEQUENCE_NODE) return fail_at(p, n, "%s must be a list of names", what);
  int cap = 0;
  for (yaml_node_item_t* it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
    const char* s = scalar(yaml_document_get_node(&p->doc, *it));
    if (!s) return fail_at(p, n, "%s must be a list of names", what);
    if (hzu_reserve(out, &cap, *count + 1, sizeof **out)) return hzu_error(p->err, HZ_ERR_MEMORY, "out of memory");
    (*out)[(*count)++] = hzu_strdup(s);
  }
  return 0;
}

static int parse_root(parse* p, yaml_node_t* root, hz_sweep* s) {
  static const char* keys[] = {"model", "set", "sim", "axes", "seed", "noise", "sensor_band", "labels", "adc", NULL};
  if (!root) return hzu_error(p->err, HZ_ERR_INPUT, "%s: empty sweep file", p->path);
  if (check_keys(p, root, "the sweep file", keys)) return 1;
  double x = 0.0;
  yaml_node_t* n = hz_yaml_get(&p->doc, root, "seed");
  if (n) {
    if (number(p, n, "seed", &x)) return 1;
    if (hzu_to_seed(x, &s->seed)) return fail_at(p, n, "seed must be a whole number in [0, 2^53], got %g", x);
  }
  n = hz_yaml_get(&p->doc, root, "model");
  if (!scalar(n)) return fail_at(p, n ? n : root, "'model' (the model file) is required");
  const char* m = scalar(n);
  if (m[0] == '/' || access(m, R_OK) == 0) {
    s->model = hzu_strdup(m);
  } else { /* relative to the sweep file's folder */
    s->model = p->base_dir ? hzu_printf("%s/%s", p->base_dir, m) : hzu_strdup(m);
  }
  n = hz_yaml_get(&p->doc, root, "set");
  if (n) {
    if (n->type != YAML_MAPPING_NODE) return fail_at(p, n, "'set' must be a mapping of parameter: value");
    int cap = 0, c2 = 0, c3 = 0;
    for (yaml_node_pair_t* kv = n->data.mapping.pairs.start; kv < n->data.mapping.pairs.top; kv++) {
      yaml_node_t* k = yaml_document_get_node(&p->doc, kv->key);
      const char* v = scalar(yaml_document_get_node(&p->doc, kv->value));
      if (!scalar(k) || !v) return fail_at(p, k, "'set' values must be scalars");
      for (int i = 0; i < s->nset; i++) /* YAML allows a key twice; which value wins is unclear */
        if (strcmp(s->set_name[i], scalar(k)) == 0)
          return fail_at(p, k, "'%s' appears twice in set (first on line %d)", scalar(k), s->set_line[i]);
      if (s->nset >= hzu_limit(HZU_LIM_OVERRIDES))
        return fail_at(p, k, "more than %ld entries in set (the limit; raise it with %s)",
                       hzu_limit(HZU_LIM_OVERRIDES), hzu_limit_env(HZU_LIM_OVERRIDES));
      if (hzu_reserve(&s->set_name, &cap, s->nset + 1, sizeof *s->set_name) ||
          hzu_reserve(&s->set_value, &c2, s->nset + 1, sizeof *s->set_value) ||
          hzu_reserve(&s->set_line, &c3, s->nset + 1, sizeof *s->set_line))
        return hzu_error(p->err, HZ_ERR_MEMORY, "out of memory");
      s->set_name[s->nset] = hzu_strdup(scalar(k));
      s->set_value[s->nset] = hzu_strdup(v);
      s->set_line[s->nset] = (int)k->start_mark.line + 1;
      s->nset++;
    }
  }
  n = hz_yaml_get(&p->doc, root, "sim");
  if (n) {
    static const char* sk[] = {"settle", "t_end",  "duration", "fs", "channels",
                               "rtol",   "solver", "linsol",   NULL};
    if (check_keys(p, n, "sim", sk)) return 1;
    /* the recorded time is t_end, as in every other interface; `duration`, its older name in
     * sweep files, is the same setting (the same field, so the same sweep identity) */
    const char* nk[4] = {"settle", "t_end", "fs", "rtol"};
    double* dst[4] = {&s->settle, &s->duration, &s->fs, &s->rtol};
    yaml_node_t* old = hz_yaml_get(&p->doc, n, "duration");
    if (old && hz_yaml_get(&p->doc, n, "t_end"))
      return fail_at(p, old, "sim: t_end and duration are the same setting; give one of them");
    for (int i = 0; i < 4; i++) {
      yaml_node_t* v = hz_yaml_get(&p->doc, n, nk[i]);
      if (!v && i == 1 && old) v = old, nk[i] = "duration";
      if (!v) continue;
      if (number(p, v, nk[i], dst[i])) return 1;
      if (*dst[i] < 0 || (i > 0 && *dst[i] == 0)) return fail_at(p, v, "sim.%s must be > 0", nk[i]);
    }
    yaml_node_t* v = hz_yaml_get(&p->doc, n, "solver");
    if (v) {
      const char* sv = scalar(v);
      hz_solver so;
      if (hz_solver_from_name(sv, &so))
        return fail_at(p, v, "sim.solver must be %s", hz_solver_names());
      s->solver = so;
    }
    v = hz_yaml_get(&p->doc, n, "linsol");
    if (v) {
      const char* sv = scalar(v);
      hz_linsol ls;
      if (hz_linsol_from_name(sv, &ls)) return fail_at(p, v, "sim.linsol must be %s", hz_linsol_names());
      s->linsol = ls;
    }
    v = hz_yaml_get(&p->doc, n, "channels");
    if (v) {
      s->chan_line = (int)v->start_mark.line + 1;
      if (str_list(p, v, "sim.channels", &s->chan, &s->nchan)) return 1;
      if (s->nchan > hzu_limit(HZU_LIM_CHANNELS))
        return fail_at(p, v, "sim.channels lists %d channels, above the limit of %ld (raise it with %s)",
                       s->nchan, hzu_limit(HZU_LIM_CHANNELS), hzu_limit_env(HZU_LIM_CHANNELS));
    }
  }
  s->noise_seed = s->seed ^ 0x6e6f697365ull; /* also for a model's own noise floor */
  n = hz_yaml_get(&p->doc, root, "noise");
  if (n) {
    static const char* nk[] = {"snr_db", "seed", "rms", "color", "band", NULL};
    if (check_keys(p, n, "noise", nk)) return 1;
    yaml_node_t* v = hz_yaml_get(&p->doc, n, "snr_db");
    yaml_node_t* vr = hz_yaml_get(&p->doc, n, "rms");
    if (!v && !vr) return fail_at(p, n, "noise needs snr_db or rms");
    if (v && number(p, v, "noise.snr_db", &s->snr_db)) return 1;
    s->noise = v != NULL; /* the relative part */
    if (vr) { /* physics.md 12.6 */
      if (number(p, vr, "noise.rms", &s->noise_rms)) return 1;
      if (s->noise_rms < 0) return fail_at(p, vr, "noise.rms must be >= 0 (the channel's units)");
    }
    s->noise_lo = 1.0;
    v = hz_yaml_get(&p->doc, n, "color");
    if (v) {
      const char* c = scalar(v);
      int k = c ? hzu_choice_index("white|pink|band", c) : -1;
      if (k < 0) return fail_at(p, v, "noise.color must be white, pink or band, got '%s'", c ? c : "?");
      s->noise_color = k;
    }
    v = hz_yaml_get(&p->doc, n, "band");
    if (v) {
      double lohi[2] = {0, 0};
      int k = 0;
      if (v->type != YAML_SEQUENCE_NODE) return fail_at(p, v, "noise.band must be [low, high] in Hz");
      for (yaml_node_item_t* it = v->data.sequence.items.start; it < v->data.sequence.items.top && k < 2; it++)
        if (number(p, yaml_document_get_node(&p->doc, *it), "noise.band", &lohi[k++])) return 1;
      if (k != 2 || !(lohi[1] > lohi[0]) || lohi[0] < 0)
        return fail_at(p, v, "noise.band must be [low, high] with 0 <= low < high");
      s->noise_lo = lohi[0], s->noise_hi = lohi[1];
      if (s->noise_color == 1 && !(lohi[0] > 0)) return fail_at(p, v, "pink noise needs a low edge > 0");
    } else if (s->noise_color == 2) {
      return fail_at(p, n, "noise.color band needs noise.band: [low, high]");
    }
    s->noise_seed = s->seed ^ 0x6e6f697365ull; /* default: derived from the sweep's seed */
    v = hz_yaml_get(&p->doc, n, "seed");
    if (v) {
      if (number(p, v, "noise.seed", &x)) return 1;
      if (hzu_to_seed(x, &s->noise_seed))
        return fail_at(p, v, "noise.seed must be a whole number in [0, 2^53], got %g", x);
    }
  }
  n = hz_yaml_get(&p->doc, root, "adc");
  if (n) {
    static const char* ak[] = {"bits", "range", NULL};
    if (check_keys(p, n, "adc", ak)) return 1;
    yaml_node_t* b = hz_yaml_get(&p->doc, n, "bits");
    yaml_node_t* r = hz_yaml_get(&p->doc, n, "range");
    if (!b || !r) return fail_at(p, n, "adc needs bits and range");
    double bits = 0;
    if (number(p, b, "adc.bits", &bits) || number(p, r, "adc.range", &s->adc_range)) return 1;
    if (bits != floor(bits) || bits < 1 || bits > 32) return fail_at(p, b, "adc.bits must be an integer 1-32");
    if (!(s->adc_range > 0)) return fail_at(p, r, "adc.range must be > 0 (the full span, channel units)");
    s->adc_bits = (int)bits;
  }
  n = hz_yaml_get(&p->doc, root, "sensor_band");
  if (n) {
    double lohi[2];
    int k = 0;
    if (n->type != YAML_SEQUENCE_NODE) return fail_at(p, n, "sensor_band must be [low, high] in Hz");
    for (yaml_node_item_t* it = n->data.sequence.items.start; it < n->data.sequence.items.top && k < 2; it++)
      if (number(p, yaml_document_get_node(&p->doc, *it), "sensor_band", &lohi[k++])) return 1;
    if (k != 2 || !(lohi[1] > lohi[0]) || lohi[0] < 0) return fail_at(p, n, "sensor_band must be [low, high] with 0 <= low < high");
    s->band = 1;
    s->band_lo = lohi[0];
    s->band_hi = lohi[1];
  }
  n = hz_yaml_get(&p->doc, root, "labels");
  if (n && str_list(p, n, "labels", &s->label, &s->nlabel)) return 1;
  n = hz_yaml_get(&p->doc, root, "axes");
  if (n) {
    if (n->type != YAML_MAPPING_NODE) return fail_at(p, n, "'axes' must be a mapping of parameter: values");
    int na = (int)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
    if (s->nset + (long)na > hzu_limit(HZU_LIM_OVERRIDES))
      return fail_at(p, n, "%d entries in set and axes, above the limit of %ld (raise it with %s)",
                     s->nset + na, hzu_limit(HZU_LIM_OVERRIDES), hzu_limit_env(HZU_LIM_OVERRIDES));
    s->axis = calloc((size_t)(na ? na : 1), sizeof *s->axis);
    if (!s->axis) return hzu_error(p->err, HZ_ERR_MEMORY, "out of memory");
    for (yaml_node_pair_t* kv = n->data.mapping.pairs.start; kv < n->data.mapping.pairs.top; kv++) {
      yaml_node_t* k = yaml_document_get_node(&p->doc, kv->key);
      if (!scalar(k)) return fail_at(p, k, "axis names must be parameter names");
      for (int i = 0; i < s->naxis; i++)
        if (strcmp(s->axis[i].name, scalar(k)) == 0) return fail_at(p, k, "axis '%s' appears twice", scalar(k));
      for (int i = 0; i < s->nset; i++)
        if (strcmp(s->set_name[i], scalar(k)) == 0) return fail_at(p, k, "'%s' is both in set and in axes", scalar(k));
      if (parse_axis(p, k, yaml_document_get_node(&p->doc, kv->value), &s->axis[s->naxis++], s->seed)) return 1;
    }
  }
  /* cases: the product of the axes' lengths, bounded at load so that neither a run nor a
   * --dry-run starts on 10^8 of them */
  long maxcase = hzu_limit(HZU_LIM_CASES);
  double ncase = 1;
  for (int i = 0; i < s->naxis; i++) ncase *= s->axis[i].n;
  if (ncase > (double)maxcase)
    return fail_at(p, n ? n : root, "the sweep has %.4g cases, above the limit of %ld (raise it with %s)",
                   ncase, maxcase, hzu_limit_env(HZU_LIM_CASES));
  s->ncase = (long)ncase;
  return 0;
}

/* The one parser behind hz_sweep_load and hz_sweep_load_text: text (n bytes), named `name` in
 * messages, the model relative to base_dir. */
static int load_text(const char* text, size_t n, const char* name, const char* base_dir, hz_sweep* s,
                     hz_error* err) {
  memset(s, 0, sizeof *s);
  s->solver = s->linsol = -1;
  s->path = hzu_strdup(name);
  s->text = malloc(n + 1);
  if (!s->path || !s->text) {
    hz_sweep_free(s);
    return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  }
  memcpy(s->text, text, n);
  s->text[n] = 0;
  s->text_len = n;
  yaml_parser_t yp;
  parse p = {.path = name, .base_dir = base_dir, .err = err};
  yaml_parser_initialize(&yp);
  yaml_parser_set_input_string(&yp, (const unsigned char*)s->text, n);
  int rc;
  if (!yaml_parser_load(&yp, &p.doc)) {
    rc = hzu_error(err, HZ_ERR_INPUT, "%s:%zu:%zu: YAML syntax error: %s%s%s", name,
                   yp.problem_mark.line + 1, yp.problem_mark.column + 1,
                   yp.problem ? yp.problem : "?", yp.context ? " " : "", yp.context ? yp.context : "");
  } else {
    rc = parse_root(&p, yaml_document_get_root_node(&p.doc), s);
    yaml_document_delete(&p.doc);
  }
  yaml_parser_delete(&yp);
  if (rc) hz_sweep_free(s);
  return rc;
}

int hz_sweep_load_text(const char* text, const char* name, const char* base_dir, hz_sweep* s,
                       hz_error* err) {
  memset(s, 0, sizeof *s);
  if (!text) return hzu_error(err, HZ_ERR_INPUT, "%s: no sweep text", name ? name : "(text)");
  return load_text(text, strlen(text), name ? name : "(text)", base_dir, s, err);
}

int hz_sweep_load(const char* path, hz_sweep* s, hz_error* err) {
  memset(s, 0, sizeof *s);
  FILE* f = fopen(path, "rb");
  if (!f) return hzu_error(err, HZ_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  char* buf = NULL;
  size_t n = 0, cap = 0;
  for (;;) {
    if (n + 4096 > cap) {
      char* nb = realloc(buf, cap = cap ? 2 * cap : 8192);
      if (!nb) {
        free(buf);
        fclose(f);
        return hzu_error(err, HZ_ERR_MEMORY, "%s: out of memory", path);
      }
      buf = nb;
    }
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) break;
  }
  int bad = ferror(f);
  fclose(f);
  if (bad) {
    free(buf);
    return hzu_error(err, HZ_ERR_IO, "%s: cannot read", path);
  }
  const char* slash = strrchr(path, '/');
  char* dir = slash ? hzu_printf("%.*s", (int)(slash - path), path) : NULL;
  int rc = (slash && !dir) ? hzu_error(err, HZ_ERR_MEMORY, "out of memory")
                           : load_text(buf ? buf : "", n, path, dir, s, err);
  free(dir);
  free(buf);
  return rc;
}

void hz_sweep_free(hz_sweep* s) {
  for (int i = 0; i < s->nset; i++) free(s->set_name[i]), free(s->set_value[i]);
  for (int i = 0; i < s->naxis; i++) {
    for (int k = 0; k < s->axis[i].n; k++) free(s->axis[i].values[k]);
    free(s->axis[i].values);
    free(s->axis[i].name);
  }
  for (int i = 0; i < s->nchan; i++) free(s->chan[i]);
  for (int i = 0; i < s->nlabel; i++) free(s->label[i]);
  free(s->set_name);
  free(s->set_value);
  free(s->set_line);
  free(s->axis);
  free(s->chan);
  free(s->label);
  free(s->model);
  free(s->path);
  free(s->text);
  memset(s, 0, sizeof *s);
}

int hz_sweep_case(const hz_sweep* s, long k, hz_override* out) {
  int n = 0;
  for (int i = 0; i < s->nset; i++) out[n++] = (hz_override){s->set_name[i], s->set_value[i]};
  long stride = s->ncase;
  for (int i = 0; i < s->naxis; i++) { /* first axis slowest */
    stride /= s->axis[i].n;
    out[n++] = (hz_override){s->axis[i].name, s->axis[i].values[(k / stride) % s->axis[i].n]};
  }
  return n;
}
