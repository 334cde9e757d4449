/*
 * test_spec_build.c — a model built in C through the public builder (hertz.h) is the model the
 * Lua file builds: models/examples/two_mass.lua, element by element, integrates to bit-identical
 * channels; a bearing's defect records are set as numbers; and every wrong call is refused with
 * a message naming the element, its type and the parameter, as the Lua path does.
 */
#include "hertz.h"
#include "test_util.h"

static hz_spec* two_mass(hz_error* err) {
  hz_spec* s = hz_spec_create("two_mass", err);
  const char* x[] = {"x"};
  int rc = !s;
  for (int i = 1; !rc && i <= 2; i++) {
    char name[8];
    snprintf(name, sizeof name, "m%d", i);
    int b = hz_spec_element(s, "body", name, err);
    rc |= b < 0 || hz_spec_set_number(s, b, "mass", 1.0, err) || hz_spec_set_strings(s, b, "dofs", x, 1, err);
  }
  int k1 = rc ? -1 : hz_spec_element(s, "spring", "k1", err);
  rc |= k1 < 0 || hz_spec_set_string(s, k1, "a", "m1.x", err) || hz_spec_set_number(s, k1, "k", 1e4, err) ||
        hz_spec_set_number(s, k1, "c", 2.0, err);
  int k2 = rc ? -1 : hz_spec_element(s, "spring", "k2", err);
  rc |= k2 < 0 || hz_spec_set_string(s, k2, "a", "m1.x", err) || hz_spec_set_string(s, k2, "b", "m2.x", err) ||
        hz_spec_set_number(s, k2, "k", 1e4, err) || hz_spec_set_number(s, k2, "c", 2.0, err);
  rc |= rc || hz_spec_initial(s, "m1.x", 1e-3, NAN, err) || hz_spec_simulation(s, 1.0, 0.0, 2000, err) ||
        hz_spec_channel(s, "x1", "m1.x", NULL, err) || hz_spec_channel(s, "x2", "m2.x", NULL, err) ||
        hz_spec_channel(s, "a2", "m2.x", "acceleration", err) ||
        hz_spec_element_channel(s, "f2", "k2", "force", err);
  if (rc) hz_spec_free(s), s = NULL;
  return s;
}

static void same_as_lua(void) {
  hz_error err = {0};
  hz_spec* s = two_mass(&err);
  CHECK(s != NULL, "building two_mass in C: %s", err.msg);
  if (!s) return;
  hz_model* mc = hz_compile(s, &err);
  hz_spec_free(s);
  CHECK(mc != NULL, "compiling the C-built two_mass: %s", err.msg);
  if (!mc) return;
  hz_model* ml = hzt_model("models/examples/two_mass.lua", NULL, 0);
  CHECK(mc->ndof == ml->ndof && mc->nchan == ml->nchan && mc->nnz == ml->nnz,
        "C-built: %d DOFs, %d channels, %d nonzeros; Lua: %d, %d, %d", mc->ndof, mc->nchan, mc->nnz,
        ml->ndof, ml->nchan, ml->nnz);
  hz_options oc, ol;
  hz_options_default(&oc, mc);
  hz_options_default(&ol, ml);
  oc.t_end = ol.t_end = 0.2;
  hzt_series a = hzt_run(mc, &oc), b = hzt_run(ml, &ol);
  CHECK(a.n == 400 && a.n == b.n && a.nchan == 4 && b.nchan == 4, "samples %ld / %ld", a.n, b.n);
  int same = a.n == b.n && memcmp(a.v, b.v, (size_t)a.n * 4 * sizeof *a.v) == 0 &&
             memcmp(a.t, b.t, (size_t)a.n * sizeof *a.t) == 0;
  CHECK(same, "the C-built two_mass differs from the Lua file's");
  if (same) printf("  ok  C-built two_mass: %ld samples x 4 channels, bit-identical to the Lua model\n", a.n);
  hzt_series_free(&a), hzt_series_free(&b);
  hz_model_free(mc);
  hz_model_free(ml);
}

static void expect(int rc, const hz_error* err, const char* want, const char* what) {
  CHECK(rc != 0 && strstr(err->msg, want) != NULL, "%s: rc %d, '%s' (want '%s')", what, rc, err->msg, want);
  if (rc && strstr(err->msg, want)) printf("  ok  %-28s -> %s\n", what, err->msg);
}

static void errors(void) {
  hz_error err = {0};
  hz_spec* s = hz_spec_create("bad", &err);
  int e = hz_spec_element(s, "gearbox", "g", &err);
  expect(e >= 0 ? 0 : 1, &err, "no element type 'gearbox' (element types: body, spring", "unknown type");
  e = hz_spec_element(s, "spring", "k1", &err);
  CHECK(e == 0, "a spring: %d (%s)", e, err.msg);
  err = (hz_error){0};
  expect(hz_spec_set_number(s, e, "stiffnes", 1.0, &err), &err,
         "element 'k1' (spring): unknown parameter 'stiffnes' (known: a, b, k, c)", "unknown parameter");
  err = (hz_error){0};
  expect(hz_spec_set_number(s, e, "k", 0.0, &err), &err,
         "element 'k1' (spring): parameter 'k' must be in (0, inf] N/m, got 0", "out of range");
  err = (hz_error){0};
  expect(hz_spec_set_number(s, e, "a", 1.0, &err), &err, "element 'k1' (spring): parameter 'a' must be set with its own kind",
         "wrong kind");
  err = (hz_error){0};
  expect(hz_spec_element(s, "spring", "k1", &err) >= 0 ? 0 : 1, &err, "element 'k1' (spring): the name is taken",
         "duplicate name");
  err = (hz_error){0};
  hz_model* m = hz_compile(s, &err);
  expect(m ? 0 : 1, &err, "C:1: element 'k1' (spring): parameter 'a' is required", "required at compile");
  hz_model_free(m);
  hz_spec_free(s);
}

/* names: the set the Lua loader checks, with the same messages; the time column's name */
static void names(void) {
  hz_error err = {0};
  expect(hz_spec_create("x\"\nsystem 'id'", &err) ? 0 : 1, &err,
         "model name 'x\"\\x0Asystem \\x27id\\x27': character 2 ('\"') is not allowed", "model name");
  err = (hz_error){0};
  hz_spec* s = hz_spec_create("names", &err);
  CHECK(s != NULL, "hz_spec_create: %s", err.msg);
  expect(hz_spec_element(s, "body", "a.b", &err) >= 0 ? 0 : 1, &err,
         "body: element name 'a.b': character 2 ('.') is not allowed (names are letters, digits, '_' and '-'",
         "element name");
  err = (hz_error){0};
  int b = hz_spec_element(s, "body", "b", &err);
  const char* bad_dof[] = {"-x"};
  err = (hz_error){0};
  expect(hz_spec_set_strings(s, b, "dofs", bad_dof, 1, &err), &err,
         "element 'b' (body): parameter 'dofs'[1] '-x': character 1 ('-') is not allowed first", "DOF name");
  err = (hz_error){0};
  expect(hz_spec_channel(s, "t", "b.x", "displacement", &err), &err,
         "channel name 't' is reserved for the time column of the data files", "channel t");
  err = (hz_error){0};
  expect(hz_spec_channel(s, "", "b.x", "displacement", &err), &err, "channel name '': a name cannot be empty",
         "empty channel");
  err = (hz_error){0};
  expect(hz_spec_element_channel(s, "a,b", "b", "force", &err), &err,
         "channel name 'a,b': character 2 (',') is not allowed", "element channel name");
  char longname[200];
  memset(longname, 'a', 129), longname[129] = 0;
  err = (hz_error){0};
  expect(hz_spec_channel(s, longname, "b.x", "displacement", &err), &err, "129 bytes, the limit is 128",
         "long name");
  err = (hz_error){0};
  CHECK(hz_spec_channel(s, "b.x:disp", "b.x", "displacement", &err) == 0, "a legitimate name: %s", err.msg);
  hz_spec_free(s);
}

/* a bearing's defects as numbers: the fields in the type's order, the race as its choice index */
static void records(void) {
  hz_error err = {0};
  const hze_type* t = hz_find_type("ball_bearing");
  const hze_param* defects = NULL;
  for (int i = 0; t && i < t->nparam; i++)
    if (strcmp(t->params[i].name, "defects") == 0) defects = &t->params[i];
  CHECK(defects && defects->kind == HZE_RECORDS, "ball_bearing has a 'defects' records parameter");
  if (!defects) return;
  hz_spec* s = hz_spec_create("rec", &err);
  int b = hz_spec_element(s, "ball_bearing", "b", &err);
  double* v = calloc((size_t)defects->nfields * 2, sizeof *v);
  for (int f = 0; f < defects->nfields; f++) {
    const char* fn = defects->fields[f].name;
    double x = strcmp(fn, "width") == 0 ? 3e-4 : strcmp(fn, "depth") == 0 ? 1e-3 : defects->fields[f].def;
    v[f] = v[defects->nfields + f] = x;
  }
  CHECK(hz_spec_set_numbers(s, b, "defects", v, 2 * defects->nfields, &err) == 0, "two defects: %s", err.msg);
  err = (hz_error){0};
  expect(hz_spec_set_numbers(s, b, "defects", v, defects->nfields + 1, &err), &err,
         "not a whole number of records", "a partial record");
  free(v);
  hz_spec_free(s);
}

/* One return convention (hertz.h): every setter returns the status it put in err->code, as every
 * hz_ call does; hz_spec_element returns the index, or -1 with the status in err->code. */
static void statuses(void) {
  hz_error err = {0};
  hz_spec* s = hz_spec_create("codes", &err);
  int e = hz_spec_element(s, "spring", "k1", &err);
  CHECK(e == 0, "a spring: %d (%s)", e, err.msg);
  const double v[2] = {1, 2};
  const char* names2[] = {"x", "y"};
  int rc[8];
  const char* what[8] = {"set_number (unknown)", "set_number (range)", "set_string (kind)",
                         "set_numbers (kind)",   "set_strings (kind)", "channel (dof)",
                         "initial (no dof)",     "simulation (t_end)"};
  hz_error errs[8] = {{0}};
  rc[0] = hz_spec_set_number(s, e, "stiffnes", 1.0, &errs[0]);
  rc[1] = hz_spec_set_number(s, e, "k", -1.0, &errs[1]);
  rc[2] = hz_spec_set_string(s, e, "k", "m1.x", &errs[2]);
  rc[3] = hz_spec_set_numbers(s, e, "k", v, 2, &errs[3]);
  rc[4] = hz_spec_set_strings(s, e, "k", names2, 2, &errs[4]);
  rc[5] = hz_spec_channel(s, "x", NULL, "displacement", &errs[5]);
  rc[6] = hz_spec_initial(s, NULL, 0.0, 0.0, &errs[6]);
  rc[7] = hz_spec_simulation(s, 0.0, 0.0, 1000.0, &errs[7]);
  for (int i = 0; i < 8; i++)
    CHECK(rc[i] == HZ_ERR_INPUT && errs[i].code == HZ_ERR_INPUT, "%s: rc %d, err.code %d (%s)",
          what[i], rc[i], (int)errs[i].code, errs[i].msg);
  err = (hz_error){0};
  int dup = hz_spec_element(s, "spring", "k1", &err);
  CHECK(dup == -1 && err.code == HZ_ERR_INPUT, "a taken name: %d, err.code %d", dup, (int)err.code);
  err = (hz_error){0};
  CHECK(hz_spec_set_number(s, e, "k", 5e3, &err) == 0 && err.code == HZ_OK, "a good value: %s",
        err.msg);
  hz_spec_free(s);
}

int main(void) {
  statuses();
  same_as_lua();
  errors();
  records();
  names();
  return hzt_finish();
}
