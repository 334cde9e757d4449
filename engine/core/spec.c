/*
 * spec.c — the mutable model description.  A spec is what a Lua model file builds: element
 * instances with their parameter values (already checked against each type's parameter table),
 * channels, initial conditions and declared model parameters.  Nothing is resolved here: DOF
 * names are only strings until hz_compile.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

hz_spec* hz_spec_new(const char* name, const char* path) {
  hz_spec* s = calloc(1, sizeof *s);
  if (!s) return NULL;
  s->name = hzu_strdup(name ? name : "model");
  s->path = hzu_strdup(path ? path : "");
  if (!s->name || !s->path) {
    hz_spec_free(s);
    return NULL;
  }
  return s;
}

void hz_value_free(hz_value* v) {
  free(v->str);
  free(v->arr);
  if (v->strs)
    for (int i = 0; i < v->n; i++) free(v->strs[i]);
  free(v->strs);
  memset(v, 0, sizeof *v);
}

static void free_param(hz_model_param* p) {
  free(p->name);
  free(p->value);
  free(p->fallback);
  free(p->unit);
  free(p->doc);
  free(p->choices);
}

void hz_spec_free(hz_spec* s) {
  if (!s) return;
  for (int i = 0; i < s->nelem; i++) {
    hz_spec_elem* e = &s->elem[i];
    for (int k = 0; k < e->type->nparam; k++) hz_value_free(&e->val[k]);
    free(e->val);
    free(e->name);
    free(e->src);
  }
  for (int i = 0; i < s->nchan; i++) {
    free(s->chan[i].name);
    free(s->chan[i].target);
    free(s->chan[i].output);
    free(s->chan[i].src);
  }
  for (int i = 0; i < s->ninit; i++) {
    free(s->init[i].dof);
    free(s->init[i].src);
  }
  for (int i = 0; i < s->nparam; i++) free_param(&s->param[i]);
  free(s->elem);
  free(s->chan);
  free(s->init);
  free(s->param);
  free(s->name);
  free(s->path);
  free(s);
}

hz_spec_elem* hz_spec_add_element(hz_spec* s, const hze_type* type, const char* name,
                                  const char* src) {
  if (hzu_reserve(&s->elem, &s->capelem, s->nelem + 1, sizeof *s->elem)) return NULL;
  hz_spec_elem* e = &s->elem[s->nelem];
  memset(e, 0, sizeof *e);
  e->type = type;
  e->name = hzu_strdup(name);
  e->src = hzu_strdup(src ? src : "?");
  e->val = calloc((size_t)(type->nparam ? type->nparam : 1), sizeof *e->val);
  if (!e->name || !e->src || !e->val) {
    free(e->name);
    free(e->src);
    free(e->val);
    return NULL;
  }
  for (int k = 0; k < type->nparam; k++) e->val[k].num = type->params[k].def;
  s->nelem++;
  return e;
}

int hz_spec_check_range(const hze_param* p, double v, hz_error* err) {
  if (!isfinite(v))
    return hzu_error(err, HZ_ERR_INPUT, "must be a finite number, got %s",
                     isnan(v) ? "nan" : v > 0 ? "inf" : "-inf");
  if (p->kind != HZE_REAL && p->kind != HZE_INT) return 0;
  int below = (p->flags & HZE_MIN_EXCLUSIVE) ? !(v > p->min) : !(v >= p->min);
  int above = (p->flags & HZE_MAX_EXCLUSIVE) ? !(v < p->max) : !(v <= p->max);
  if (below || above) {
    const char* lo = (p->flags & HZE_MIN_EXCLUSIVE) ? "(" : "[";
    const char* hi = (p->flags & HZE_MAX_EXCLUSIVE) ? ")" : "]";
    int unit = p->unit && *p->unit;
    return hzu_error(err, HZ_ERR_INPUT, "must be in %s%g, %g%s%s%s, got %.6g", lo, p->min, p->max,
                     hi, unit ? " " : "", unit ? p->unit : "", v);
  }
  if (p->kind == HZE_INT && v != floor(v))
    return hzu_error(err, HZ_ERR_INPUT, "must be an integer, got %.6g", v);
  return 0;
}

int hz_spec_set_real(hz_spec_elem* e, int param, double v, hz_error* err) {
  const hze_param* p = &e->type->params[param];
  if (hz_spec_check_range(p, v, err)) return HZ_ERR_INPUT;
  e->val[param].num = v;
  e->val[param].set = 1;
  return 0;
}

/* ---- names ------------------------------------------------------------------------------------ */

/* Names become CSV columns, HDF5 dataset names, YAML keys, figure titles, file names of a
 * dataset's cases and command-line arguments (--set NAME=VALUE, --channel NAME): a small set of
 * characters none of these has to quote, so that no name from a stranger's file can mean
 * something else downstream. */
const char* hz_spec_escape(const char* s, size_t n, char* out, size_t size) {
  size_t o = 0, shown = 0;
  for (size_t i = 0; i < n && o + 5 < size; i++) {
    if (shown++ == 48) {
      snprintf(out + o, size - o, "...");
      return out;
    }
    unsigned char c = (unsigned char)s[i];
    if (c >= 0x20 && c < 0x7f && c != '\\' && c != '\'') out[o++] = (char)c;
    else o += (size_t)snprintf(out + o, size - o, "\\x%02X", c);
  }
  out[o] = 0;
  return out;
}

static int name_char(char c, int set) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || (set == HZ_NAME_FULL && (c == '.' || c == ':'));
}

int hz_spec_check_name(const char* what, const char* s, size_t len, int set, hz_error* err) {
  static const char* allowed[] = {"letters, digits, '_' and '-'",
                                  "letters, digits, '_', '-', '.' and ':'"};
  char shown[256];
  if (!s || len == 0) return hzu_error(err, HZ_ERR_INPUT, "%s '': a name cannot be empty", what);
  hz_spec_escape(s, len, shown, sizeof shown);
  if (len > HZ_NAME_MAX)
    return hzu_error(err, HZ_ERR_INPUT, "%s '%s': %zu bytes, the limit is %d", what, shown, len,
                     HZ_NAME_MAX);
  for (size_t i = 0; i < len; i++) {
    int first = i == 0 && (s[0] == '-' || s[0] == '.' || s[0] == ':');
    if (!name_char(s[i], set) || first) {
      char c[16];
      hz_spec_escape(s + i, 1, c, sizeof c);
      return hzu_error(err, HZ_ERR_INPUT, "%s '%s': character %zu ('%s') is not allowed%s (names "
                       "are %s, starting with a letter, a digit or '_')", what, shown, i + 1, c,
                       first ? " first" : "", allowed[set]);
    }
  }
  return 0;
}

int hz_spec_reserved_channel(const char* s) { return strcmp(s, "t") == 0; }
