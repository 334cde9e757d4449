/*
 * spec_build.c — building a model in C, without Lua (hertz.h, "building a model in C").
 *
 * The same spec a model file builds, with the same checks as the Lua constructors: the element
 * type must exist, every parameter name must be the type's, every value of the right kind and in
 * its range; required parameters are checked when the element is closed (hz_spec_compile or
 * hz_compile).  Errors name the element, its type and the parameter, as the Lua path does; the
 * "file:line" of a C-built element is "C:<element index>" unless the caller gives a source.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* the names the Lua loader checks (hz_spec_check_name), with the same messages */
static int name_ok(const char* s) {
  return s && hz_spec_check_name("", s, strlen(s), HZ_NAME_FULL, NULL) == 0;
}

static int bad_name(const char* what, const char* s, int set, hz_error* err) {
  return s ? hz_spec_check_name(what, s, strlen(s), set, err) : hzu_error(err, HZ_ERR_INPUT, "%s: no name", what);
}

hz_spec* hz_spec_create(const char* name, hz_error* err) {
  if (name && bad_name("model name", name, HZ_NAME_FULL, err)) return NULL;
  hz_spec* s = hz_spec_new(name ? name : "model", "");
  if (!s) hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  return s;
}

int hz_spec_element(hz_spec* s, const char* type, const char* name, hz_error* err) {
  const hze_type* t = type ? hz_find_type(type) : NULL;
  if (!s || !t) {
    char* known = NULL;
    int n = hz_type_count();
    const char** names = malloc((size_t)(n ? n : 1) * sizeof *names);
    for (int i = 0; names && i < n; i++) names[i] = hz_type_at(i)->name;
    known = names ? hzu_name_list(names, n) : NULL;
    hzu_error(err, HZ_ERR_INPUT, "no element type '%s' (element types: %s)", type ? type : "(null)",
              known ? known : "?");
    free(known), free(names);
    return -1;
  }
  char autoname[96];
  if (!name) snprintf(autoname, sizeof autoname, "%s_%d", t->name, s->nelem + 1), name = autoname;
  char what[96];
  snprintf(what, sizeof what, "%s: element name", t->name);
  if (bad_name(what, name, HZ_NAME_IDENT, err)) return -1;
  for (int i = 0; i < s->nelem; i++)
    if (strcmp(s->elem[i].name, name) == 0)
      return hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): the name is taken", name, t->name), -1;
  if (s->nelem >= hzu_limit(HZU_LIM_ELEMENTS))
    return hzu_error(err, HZ_ERR_INPUT, "%s: the model has more than %ld elements (the limit; raise it with %s)",
                     t->name, hzu_limit(HZU_LIM_ELEMENTS), hzu_limit_env(HZU_LIM_ELEMENTS)), -1;
  char src[32];
  snprintf(src, sizeof src, "C:%d", s->nelem + 1);
  if (!hz_spec_add_element(s, t, name, src)) return hzu_error(err, HZ_ERR_MEMORY, "out of memory"), -1;
  return s->nelem - 1;
}

/* the element and its parameter `param`, or an error naming what is wrong */
static hz_spec_elem* lookup(hz_spec* s, int elem, const char* param, int* k, hz_error* err) {
  if (!s || elem < 0 || elem >= s->nelem) {
    hzu_error(err, HZ_ERR_INPUT, "no element %d in the spec (it has %d)", elem, s ? s->nelem : 0);
    return NULL;
  }
  hz_spec_elem* e = &s->elem[elem];
  for (int i = 0; param && i < e->type->nparam; i++)
    if (strcmp(e->type->params[i].name, param) == 0) return *k = i, e;
  const char** names = malloc((size_t)(e->type->nparam ? e->type->nparam : 1) * sizeof *names);
  for (int i = 0; names && i < e->type->nparam; i++) names[i] = e->type->params[i].name;
  char* known = names ? hzu_name_list(names, e->type->nparam) : NULL;
  hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): unknown parameter '%s' (known: %s)", e->name,
            e->type->name, param ? param : "(null)", known ? known : "?");
  free(known), free(names);
  return NULL;
}

static int wrong_kind(const hz_spec_elem* e, const hze_param* p, const char* want, hz_error* err) {
  return hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): parameter '%s' must be %s", e->name,
                   e->type->name, p->name, want);
}

static int out_of_range(const hz_spec_elem* e, const hze_param* p, int index, const hz_error* why,
                        hz_error* err) {
  if (index >= 0)
    return hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): parameter '%s'[%d] %s", e->name,
                     e->type->name, p->name, index + 1, why->msg);
  return hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): parameter '%s' %s", e->name, e->type->name,
                   p->name, why->msg);
}

int hz_spec_set_number(hz_spec* s, int elem, const char* param, double v, hz_error* err) {
  int k;
  hz_spec_elem* e = lookup(s, elem, param, &k, err);
  if (!e) return HZ_ERR_INPUT;
  const hze_param* p = &e->type->params[k];
  hz_error why = {0};
  if (p->kind == HZE_BOOL) {
    if (v != 0.0 && v != 1.0) return wrong_kind(e, p, "true (1) or false (0)", err);
    e->val[k].num = v, e->val[k].set = 1;
    return 0;
  }
  if (p->kind != HZE_REAL && p->kind != HZE_INT) return wrong_kind(e, p, "set with its own kind (not a number)", err);
  if (hz_spec_set_real(e, k, v, &why)) return out_of_range(e, p, -1, &why, err);
  return 0;
}

int hz_spec_set_string(hz_spec* s, int elem, const char* param, const char* v, hz_error* err) {
  int k;
  hz_spec_elem* e = lookup(s, elem, param, &k, err);
  if (!e) return HZ_ERR_INPUT;
  const hze_param* p = &e->type->params[k];
  if (!v) return wrong_kind(e, p, "a string", err);
  if (p->kind == HZE_ENUM) {
    int i = hzu_choice_index(p->choices, v);
    if (i < 0)
      return hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): parameter '%s' must be one of %s, got '%s'",
                       e->name, e->type->name, p->name, p->choices, v);
    e->val[k].num = i, e->val[k].set = 1;
    return 0;
  }
  if (p->kind != HZE_DOF && p->kind != HZE_BODY) return wrong_kind(e, p, "set with its own kind (not a string)", err);
  if (!name_ok(v)) return wrong_kind(e, p, p->kind == HZE_DOF ? "a DOF name" : "a body name", err);
  char* c = hzu_strdup(v);
  if (!c) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  free(e->val[k].str);
  e->val[k].str = c, e->val[k].set = 1;
  return 0;
}

int hz_spec_set_numbers(hz_spec* s, int elem, const char* param, const double* v, int n, hz_error* err) {
  int k;
  hz_spec_elem* e = lookup(s, elem, param, &k, err);
  if (!e) return HZ_ERR_INPUT;
  const hze_param* p = &e->type->params[k];
  if (p->kind != HZE_REALS && p->kind != HZE_RECORDS) return wrong_kind(e, p, "set with its own kind (not a list of numbers)", err);
  int nf = p->kind == HZE_RECORDS ? p->nfields : 1;
  if (n < 0 || (n && !v) || n > hzu_limit(HZU_LIM_LIST) || (nf > 0 && n % nf))
    return hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): parameter '%s': %d values%s", e->name,
                     e->type->name, p->name, n, nf > 1 ? ", not a whole number of records" : "");
  hz_error why = {0};
  for (int i = 0; i < n; i++) {
    const hze_param* fp = p->kind == HZE_RECORDS ? &p->fields[i % nf] : p;
    /* a record's enum field is its choice index, a bool field 0 or 1 */
    if ((fp->kind == HZE_REAL || fp->kind == HZE_INT) && hz_spec_check_range(fp, v[i], &why))
      return out_of_range(e, p, i, &why, err);
    if ((fp->kind == HZE_ENUM || fp->kind == HZE_BOOL) && (v[i] != floor(v[i]) || v[i] < 0))
      return hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): parameter '%s'[%d] (field '%s') must be "
                       "a choice index", e->name, e->type->name, p->name, i + 1, fp->name);
  }
  double* a = malloc((size_t)(n ? n : 1) * sizeof *a);
  if (!a) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  if (n) memcpy(a, v, (size_t)n * sizeof *a);
  free(e->val[k].arr);
  e->val[k].arr = a;
  e->val[k].n = n / nf;
  e->val[k].set = 1;
  return 0;
}

int hz_spec_set_strings(hz_spec* s, int elem, const char* param, const char* const* v, int n, hz_error* err) {
  int k;
  hz_spec_elem* e = lookup(s, elem, param, &k, err);
  if (!e) return HZ_ERR_INPUT;
  const hze_param* p = &e->type->params[k];
  if (p->kind != HZE_STRINGS) return wrong_kind(e, p, "set with its own kind (not a list of names)", err);
  if (n < 0 || (n && !v) || n > hzu_limit(HZU_LIM_LIST))
    return hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): parameter '%s': %d names", e->name, e->type->name, p->name, n);
  for (int i = 0; i < n; i++) {
    char what[300];
    snprintf(what, sizeof what, "element '%s' (%s): parameter '%s'[%d]", e->name, e->type->name, p->name, i + 1);
    if (bad_name(what, v[i], HZ_NAME_IDENT, err)) return HZ_ERR_INPUT;
  }
  char** a = calloc((size_t)(n ? n : 1), sizeof *a);
  if (!a) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  for (int i = 0; i < n; i++)
    if (!(a[i] = hzu_strdup(v[i]))) {
      for (int j = 0; j < i; j++) free(a[j]);
      free(a);
      return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    }
  hz_value_free(&e->val[k]);
  e->val[k].strs = a, e->val[k].n = n, e->val[k].set = 1;
  return 0;
}

/* a channel's name: a name, and not the time column's */
static int bad_channel_name(const char* name, hz_error* err) {
  if (bad_name("channel name", name, HZ_NAME_FULL, err)) return HZ_ERR_INPUT;
  if (hz_spec_reserved_channel(name))
    return hzu_error(err, HZ_ERR_INPUT, "channel name '%s' is reserved for the time column of the "
                     "data files: name the channel differently", name), 1;
  return 0;
}

int hz_spec_channel(hz_spec* s, const char* name, const char* dof, const char* quantity, hz_error* err) {
  int kind = hzu_choice_index("displacement|velocity|acceleration", quantity ? quantity : "displacement");
  if (!s || !dof || !name_ok(dof) || kind < 0)
    return hzu_error(err, HZ_ERR_INPUT, "channel: a DOF name and quantity displacement, velocity or "
                     "acceleration (got '%s', '%s')", dof ? dof : "(null)", quantity ? quantity : "");
  if (bad_channel_name(name ? name : dof, err)) return HZ_ERR_INPUT;
  hz_spec_chan c = {hzu_strdup(name ? name : dof), hzu_strdup(dof), NULL, kind, hzu_strdup("C")};
  if (!c.name || !c.target || !c.src || s->nchan >= hzu_limit(HZU_LIM_CHANNELS) ||
      hzu_reserve(&s->chan, &s->capchan, s->nchan + 1, sizeof *s->chan)) {
    int over = s->nchan >= hzu_limit(HZU_LIM_CHANNELS);
    free(c.name), free(c.target), free(c.src);
    return over ? hzu_error(err, HZ_ERR_INPUT, "channel: more than %ld channels (raise it with %s)",
                            hzu_limit(HZU_LIM_CHANNELS), hzu_limit_env(HZU_LIM_CHANNELS))
                : hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  }
  s->chan[s->nchan++] = c;
  return 0;
}

int hz_spec_element_channel(hz_spec* s, const char* name, const char* element, const char* output,
                            hz_error* err) {
  if (!s || !element || !output || !name_ok(element))
    return hzu_error(err, HZ_ERR_INPUT, "channel: an element channel needs an element and an output");
  if (name && bad_channel_name(name, err)) return HZ_ERR_INPUT;
  if (!name) {
    char* dflt = hzu_printf("%s.%s", element, output);
    if (!dflt) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    int bad = bad_channel_name(dflt, err);
    free(dflt);
    if (bad) return HZ_ERR_INPUT;
  }
  hz_spec_chan c = {name ? hzu_strdup(name) : hzu_printf("%s.%s", element, output), hzu_strdup(element),
                    hzu_strdup(output), HZ_CHAN_ELEMENT, hzu_strdup("C")};
  if (!c.name || !c.target || !c.output || !c.src ||
      hzu_reserve(&s->chan, &s->capchan, s->nchan + 1, sizeof *s->chan)) {
    free(c.name), free(c.target), free(c.output), free(c.src);
    return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  }
  s->chan[s->nchan++] = c;
  return 0;
}

int hz_spec_initial(hz_spec* s, const char* dof, double disp, double vel, hz_error* err) {
  if (!s || !dof || !name_ok(dof)) return hzu_error(err, HZ_ERR_INPUT, "initial: a DOF name is required");
  if (isinf(disp) || isinf(vel)) return hzu_error(err, HZ_ERR_INPUT, "initial %s: values must be finite", dof);
  hz_spec_init in = {hzu_strdup(dof), isnan(disp) ? 0.0 : disp, isnan(vel) ? 0.0 : vel, !isnan(disp),
                     !isnan(vel), hzu_strdup("C")};
  if (!in.dof || !in.src || hzu_reserve(&s->init, &s->capinit, s->ninit + 1, sizeof *s->init)) {
    free(in.dof), free(in.src);
    return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  }
  s->init[s->ninit++] = in;
  return 0;
}

int hz_spec_simulation(hz_spec* s, double t_end, double settle, double fs, hz_error* err) {
  if (!s || !(t_end > 0) || !(settle >= 0) || !(fs > 0) || isinf(t_end) || isinf(settle) || isinf(fs))
    return hzu_error(err, HZ_ERR_INPUT, "simulation: t_end and fs must be > 0 and settle >= 0 (got %g, %g, %g)",
                     t_end, fs, settle);
  s->t_end = t_end, s->settle = settle, s->fs = fs;
  return 0;
}

int hz_spec_check_required(const hz_spec* s, hz_error* err) {
  for (int i = 0; i < s->nelem; i++) {
    const hz_spec_elem* e = &s->elem[i];
    for (int k = 0; k < e->type->nparam; k++) {
      const hze_param* p = &e->type->params[k];
      if ((p->flags & HZE_REQUIRED) && !e->val[k].set)
        return hzu_error(err, HZ_ERR_INPUT, "%s: element '%s' (%s): parameter '%s' is required (%s)", e->src,
                         e->name, e->type->name, p->name, p->doc ? p->doc : "");
    }
  }
  return 0;
}
