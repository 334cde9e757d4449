/*
 * lua_model.c — runs a model file in a sandboxed Lua 5.4 state and builds its spec.
 *
 * Model files are code from strangers.  The state gets only the base, string, table, math and
 * utf8 libraries, without dofile/loadfile/collectgarbage, and `load` restricted to text chunks;
 * no io, os, debug, package or coroutine.  `require` loads Lua modules from the library folders
 * only (lib_folders; names of letters, digits and '_' separated by '.').  Memory is bounded by
 * the allocator and running time by an instruction-count hook; what Lua runs with hooks off
 * (finalizers, the collector's weak tables, message handlers after a limit, chains of __call)
 * the sandbox does not let the model reach (setmetatable, xpcall below), and a limit reached
 * cannot be caught.  Names, strings and numbers are checked where they enter.  Lua runs here,
 * at build time, and never again.
 *
 * The DSL: model "name"; param{...}; simulation{...}; channel{...}; initial{...}; one
 * constructor per element type (spring{...}); unit helpers rpm, mm, um, deg.  Every constructor
 * checks its keys against the element's parameter table and reports the caller's file:line.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <lauxlib.h>
#include <lua.h>
#include <lualib.h>

#include "internal.h"

/* The limits (engine/core/limits.c, raised by environment variables): memory 256 MiB for the
 * Lua heap and what the model makes the C side allocate together, 200 million VM instructions,
 * 60 s of wall clock.  The C library functions that can run long without executing a VM
 * instruction (string.rep, pattern matching, the table functions that loop over a length a
 * metamethod can fake) are wrapped: each call is bounded before it starts, and the hook checks
 * the wall clock between them. */
#define HZ_LUA_HOOK_EVERY 10000
/* what the compiled model and a run's data hold per DOF, charged when a model names one */
#define HZ_LUA_DOF_BYTES 512
/* pattern matching: at most this many estimated backtracking steps per call */
#define HZ_LUA_PATTERN_STEPS 2e8

typedef struct loader {
  hz_spec* spec;
  const hz_override* sets;
  int nset;
  int* used;       /* (nset) */
  char** lib; /* the folders require() searches, absolute, in order (lib_folders) */
  int nlib;
  size_t mem, mem_limit;
  size_t cmem;        /* bytes the spec (C side) holds, counted against mem_limit too */
  long instructions, instruction_limit;
  double t_start, seconds; /* wall-clock budget */
  long max_list, max_elements, max_channels;
  int auto_id;
  /* a limit, once reached, ends the model: pcall and xpcall raise it again (they would otherwise
   * catch it and let the model go on without bound).  1: trip_msg, 2: memory */
  int tripped;
  char trip_msg[640];
} loader;

static const char* LOADER_KEY = "hertz.loader";
static const char* HANDLE_MT = "hertz.element";

/* luaL_error with C's printf formats (luaL_error knows no %g): prefixed by the caller's file:line */
static int lfail(lua_State* L, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
static loader* get_loader(lua_State* L);

/* raises buf prefixed by the caller's file:line; a limit is recorded as reached first */
static int raise_msg(lua_State* L, int limit, const char* buf) {
  luaL_where(L, 1);
  lua_pushstring(L, buf);
  lua_concat(L, 2);
  if (limit) {
    loader* ld = get_loader(L);
    ld->tripped = 1;
    snprintf(ld->trip_msg, sizeof ld->trip_msg, "%s", lua_tostring(L, -1));
  }
  return lua_error(L);
}

static int lfail(lua_State* L, const char* fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return raise_msg(L, 0, buf);
}

/* a resource limit reached: like lfail, and the model cannot catch it (see loader.tripped) */
static int limit_fail(lua_State* L, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
static int limit_fail(lua_State* L, const char* fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return raise_msg(L, 1, buf);
}

/* "a, b, c" (hzu_name_list_of) as a string on the Lua stack, for an error message: lfail does not
 * return, so the list must not be held in C memory */
static const char* push_names(lua_State* L, const void* base, int n, size_t stride, size_t offset) {
  char* k = hzu_name_list_of(base, n, stride, offset);
  lua_pushstring(L, k ? k : "?");
  free(k);
  return lua_tostring(L, -1);
}

static loader* get_loader(lua_State* L) {
  lua_getfield(L, LUA_REGISTRYINDEX, LOADER_KEY);
  loader* ld = lua_touserdata(L, -1);
  lua_pop(L, 1);
  return ld;
}

static void* bounded_alloc(void* ud, void* ptr, size_t osize, size_t nsize) {
  loader* ld = ud;
  size_t old = ptr ? osize : 0;
  if (nsize == 0) {
    free(ptr);
    ld->mem -= old;
    return NULL;
  }
  if (nsize > old && ld->mem + ld->cmem + (nsize - old) > ld->mem_limit) return NULL;
  void* p = realloc(ptr, nsize);
  if (p) ld->mem = ld->mem - old + nsize;
  return p;
}

static void where_error(lua_State* L, const char* fmt, long n, const char* env) {
  lua_Debug at;
  const char* where = "?";
  int line = 0;
  for (int level = 0; lua_getstack(L, level, &at); level++) /* the innermost Lua line */
    if (lua_getinfo(L, "Sl", &at) && at.currentline > 0) {
      where = at.short_src, line = at.currentline;
      break;
    }
  lua_pushfstring(L, fmt, where, line, (lua_Integer)n, env);
  loader* ld = get_loader(L);
  ld->tripped = 1;
  snprintf(ld->trip_msg, sizeof ld->trip_msg, "%s", lua_tostring(L, -1));
  lua_error(L);
}

static void check_clock(lua_State* L, loader* ld) {
  if (hzu_wall_seconds() - ld->t_start > ld->seconds)
    where_error(L, "%s:%d: time limit exceeded (%I s of wall clock; raise it with %s)",
                (long)ld->seconds, hzu_limit_env(HZU_LIM_LUA_SECONDS));
}

/* n units of work done for the model, counted as VM instructions */
static void spend(lua_State* L, loader* ld, long n) {
  ld->instructions += n;
  if (ld->instructions > ld->instruction_limit)
    where_error(L, "%s:%d: instruction limit exceeded (%I million; raise it with %s): an endless "
                   "loop in the model?", ld->instruction_limit / 1000000,
                hzu_limit_env(HZU_LIM_LUA_MINSTR));
  check_clock(L, ld);
}

/* (the sandbox has no coroutine library: the hook is set on the one thread the model runs in) */
static void count_hook(lua_State* L, lua_Debug* ar) {
  (void)ar;
  spend(L, get_loader(L), HZ_LUA_HOOK_EVERY);
}

/* Count `bytes` the C side is about to allocate for the spec against the model's memory limit. */
static int over_budget(lua_State* L, double bytes) {
  loader* ld = get_loader(L);
  return !(bytes >= 0) || (double)ld->mem + (double)ld->cmem + bytes > (double)ld->mem_limit;
}

static void charge(lua_State* L, double bytes) {
  loader* ld = get_loader(L);
  if (over_budget(L, bytes))
    limit_fail(L, "the model exceeded its memory limit (%zu MiB) with what it asks the engine to "
             "allocate; raise it with %s", ld->mem_limit >> 20, hzu_limit_env(HZU_LIM_LUA_MEMORY_MB));
  ld->cmem += (size_t)bytes;
}

/* The length of the list at idx (its __len, if any), checked against the list limit; the C
 * side will allocate `each` bytes per entry, counted against the memory limit. */
static lua_Integer list_len(lua_State* L, int idx, const char* what, size_t each) {
  loader* ld = get_loader(L);
  lua_Integer n = luaL_len(L, idx);
  if (n < 0 || n > ld->max_list || n > INT_MAX / 64)
    limit_fail(L, "%s: a list of %lld entries (the limit is %ld; raise it with %s)", what, (long long)n,
          ld->max_list, hzu_limit_env(HZU_LIM_LIST));
  charge(L, (double)n * (double)each);
  return n;
}

/* "file:line" of the Lua code that called the running C function */
static char* caller_src(lua_State* L) {
  luaL_where(L, 1);
  const char* w = lua_tostring(L, -1);
  char* s = hzu_strdup(w && *w ? w : "?: ");
  lua_pop(L, 1);
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == ':')) s[--n] = 0;
  return s;
}

/* ---- strings, names and numbers from the model ------------------------------------------- */

/* The string (or number) at idx as a C string; NULL for any other type.  Lua strings are counted
 * and may hold NUL bytes where a C string ends: "bearings\0../x" would be read as "bearings".
 * Every string the loader keeps or compares as a C string comes through here (or check_name)
 * and is refused if it has one. */
static const char* cstring(lua_State* L, int idx, const char* what) {
  int t = lua_type(L, idx);
  if (t != LUA_TSTRING && t != LUA_TNUMBER) return NULL;
  size_t n;
  const char* s = lua_tolstring(L, idx, &n);
  if (strlen(s) != n) {
    char shown[256];
    lfail(L, "%s '%s': the string has a NUL byte (at byte %zu)", what,
          hz_spec_escape(s, n, shown, sizeof shown), strlen(s) + 1);
  }
  return s;
}

/* an optional text (unit, doc): nil gives def */
static const char* opt_text(lua_State* L, int idx, const char* what, const char* def) {
  if (lua_isnoneornil(L, idx)) return def;
  const char* s = cstring(L, idx, what);
  if (!s) lfail(L, "%s must be a string, got %s", what, luaL_typename(L, idx));
  return s;
}

/* A name (docs/lua.md "Names"): a string of the allowed characters, HZ_NAME_MAX bytes at most. */
static const char* check_name(lua_State* L, int idx, const char* what, int set) {
  if (lua_type(L, idx) != LUA_TSTRING)
    lfail(L, "%s must be a string, got %s", what, luaL_typename(L, idx));
  size_t n;
  const char* s = lua_tolstring(L, idx, &n);
  hz_error err = {0};
  if (hz_spec_check_name(what, s, n, set, &err)) lfail(L, "%s", err.msg);
  return s;
}

/* A number the model gives: a finite one (NaN and infinities never reach the spec). */
static double checked_number(lua_State* L, int idx, const char* what) {
  if (lua_type(L, idx) != LUA_TNUMBER)
    lfail(L, "%s must be a number, got %s", what, luaL_typename(L, idx));
  double v = lua_tonumber(L, idx);
  if (!isfinite(v)) lfail(L, "%s must be a finite number, got %s", what, isnan(v) ? "nan" : v > 0 ? "inf" : "-inf");
  return v;
}

/* ---- unit helpers ---------------------------------------------------------------------- */

static double unit_arg(lua_State* L, const char* fn) {
  double v = luaL_checknumber(L, 1);
  if (!isfinite(v))
    lfail(L, "%s: the argument must be a finite number, got %s", fn, isnan(v) ? "nan" : v > 0 ? "inf" : "-inf");
  return v;
}

static int u_rpm(lua_State* L) { lua_pushnumber(L, unit_arg(L, "rpm") * 2.0 * M_PI / 60.0); return 1; }
static int u_mm(lua_State* L) { lua_pushnumber(L, unit_arg(L, "mm") * 1e-3); return 1; }
static int u_um(lua_State* L) { lua_pushnumber(L, unit_arg(L, "um") * 1e-6); return 1; }
static int u_deg(lua_State* L) { lua_pushnumber(L, unit_arg(L, "deg") * M_PI / 180.0); return 1; }
static int u_to_rpm(lua_State* L) { lua_pushnumber(L, unit_arg(L, "to_rpm") * 60.0 / (2.0 * M_PI)); return 1; }

/* ---- model, simulation ----------------------------------------------------------------- */

static int l_model(lua_State* L) {
  loader* ld = get_loader(L);
  if (lua_istable(L, 1)) {
    lua_getfield(L, 1, "name");
    lua_replace(L, 1);
  }
  const char* name = check_name(L, 1, "model name", HZ_NAME_FULL);
  free(ld->spec->name);
  ld->spec->name = hzu_strdup(name);
  return 0;
}

/* t[k], a finite number, or def if absent; `bound` also lets through +-inf (a min or max) */
static double opt_field_number(lua_State* L, int t, const char* ctor, const char* k, double def,
                               int bound) {
  lua_getfield(L, t, k);
  double v = def;
  if (!lua_isnil(L, -1)) {
    char what[200];
    snprintf(what, sizeof what, "%s: '%s'", ctor, k);
    if (bound && lua_type(L, -1) == LUA_TNUMBER && isinf(lua_tonumber(L, -1)))
      v = lua_tonumber(L, -1);
    else
      v = checked_number(L, -1, what);
  }
  lua_pop(L, 1);
  return v;
}

static void check_keys(lua_State* L, int t, const char* what, const char* const* keys) {
  lua_pushnil(L);
  while (lua_next(L, t)) {
    lua_pop(L, 1);
    if (lua_type(L, -1) != LUA_TSTRING) lfail(L, "%s: keys must be names", what);
    const char* k = cstring(L, -1, what);
    int ok = 0;
    for (int i = 0; keys[i]; i++) ok |= strcmp(keys[i], k) == 0;
    if (!ok) {
      int nk = 0;
      while (keys[nk]) nk++;
      lfail(L, "%s: unknown key '%s' (known: %s)", what, k, push_names(L, keys, nk, sizeof *keys, 0));
    }
  }
}

static int l_simulation(lua_State* L) {
  static const char* keys[] = {"t_end", "settle", "fs", "start", NULL};
  luaL_checktype(L, 1, LUA_TTABLE);
  check_keys(L, 1, "simulation", keys);
  hz_spec* s = get_loader(L)->spec;
  s->t_end = opt_field_number(L, 1, "simulation", "t_end", s->t_end, 0);
  s->settle = opt_field_number(L, 1, "simulation", "settle", s->settle, 0);
  s->fs = opt_field_number(L, 1, "simulation", "fs", s->fs, 0);
  lua_getfield(L, 1, "start"); /* where runs begin: "initial" (initial{} values) or "static" */
  if (!lua_isnil(L, -1)) {
    const char* st = lua_type(L, -1) == LUA_TSTRING ? cstring(L, -1, "simulation: start") : "";
    if (strcmp(st, "static") && strcmp(st, "initial"))
      lfail(L, "simulation: start must be \"initial\" or \"static\"");
    s->start = strcmp(st, "static") == 0 ? HZ_START_STATIC : HZ_START_INITIAL;
  }
  lua_pop(L, 1);
  if (s->settle < 0 || (s->t_end != 0 && s->t_end <= 0) || (s->fs != 0 && s->fs <= 0))
    lfail(L, "simulation: t_end and fs must be > 0 and settle >= 0");
  return 0;
}

/* ---- param{} ----------------------------------------------------------------------------- */

static int parse_bool(const char* s, int* out) {
  static const char* yes[] = {"true", "1", "yes", "on"};
  static const char* no[] = {"false", "0", "no", "off"};
  for (int i = 0; i < 4; i++) {
    if (strcmp(s, yes[i]) == 0) return *out = 1, 0;
    if (strcmp(s, no[i]) == 0) return *out = 0, 0;
  }
  return -1;
}

static int l_param(lua_State* L) {
  static const char* keys[] = {"name",    "default", "unit",    "doc", "min",
                               "max",     "choices", "integer", NULL};
  loader* ld = get_loader(L);
  hz_spec* s = ld->spec;
  luaL_checktype(L, 1, LUA_TTABLE);
  check_keys(L, 1, "param", keys);
  lua_getfield(L, 1, "name");
  if (lua_isnil(L, -1)) lfail(L, "param: 'name' (a string) is required");
  const char* name = check_name(L, -1, "param name", HZ_NAME_FULL);
  for (int i = 0; i < s->nparam; i++)
    if (strcmp(s->param[i].name, name) == 0) lfail(L, "param '%s' is declared twice", name);
  lua_getfield(L, 1, "default");
  int dt = lua_type(L, -1);
  if (dt != LUA_TNUMBER && dt != LUA_TSTRING && dt != LUA_TBOOLEAN)
    lfail(L, "param '%s': 'default' must be a number, a string or a boolean", name);
  lua_getfield(L, 1, "unit");
  lua_getfield(L, 1, "doc");
  lua_getfield(L, 1, "choices");
  const char* unit = opt_text(L, -3, "param: unit", "");
  const char* doc = opt_text(L, -2, "param: doc", "");
  char choices[512] = "";
  if (lua_istable(L, -1)) {
    lua_Integer n = list_len(L, -1, "param: choices", 0);
    for (lua_Integer i = 1; i <= n; i++) {
      lua_geti(L, -1, i);
      const char* c = cstring(L, -1, "param: choice");
      if (!c) lfail(L, "param '%s': choices must be strings", name);
      /* the choices are kept as "a|b|c": a '|' or an empty choice would change the list */
      if (!*c || strchr(c, '|'))
        lfail(L, "param '%s': choice %lld is empty or has a '|'", name, (long long)i);
      if (strlen(choices) + strlen(c) + 2 > sizeof choices)
        lfail(L, "param '%s': the choices take more than %zu characters", name, sizeof choices - 1);
      if (i > 1) strcat(choices, "|");
      strcat(choices, c);
      lua_pop(L, 1);
    }
  } else if (!lua_isnil(L, -1)) {
    lfail(L, "param '%s': 'choices' must be a list of strings", name);
  }
  char what[160];
  snprintf(what, sizeof what, "param '%s'", name);
  double mn = opt_field_number(L, 1, what, "min", -HUGE_VAL, 1);
  double mx = opt_field_number(L, 1, what, "max", HUGE_VAL, 1);
  if (dt == LUA_TNUMBER) {
    char dwhat[200];
    snprintf(dwhat, sizeof dwhat, "%s: 'default'", what);
    lua_getfield(L, 1, "default");
    checked_number(L, -1, dwhat);
    lua_pop(L, 1);
  }
  /* integer = true: a count or an index (a bearing, a gear, planets), never a fraction */
  lua_getfield(L, 1, "integer");
  if (!lua_isnil(L, -1) && !lua_isboolean(L, -1))
    lfail(L, "param '%s': 'integer' must be true or false", name);
  int whole = lua_toboolean(L, -1);
  lua_pop(L, 1);

  size_t deflen = 0;
  lua_getfield(L, 1, "default");
  if (dt == LUA_TSTRING) lua_tolstring(L, -1, &deflen);
  lua_pop(L, 1);
  charge(L, 2.0 * sizeof(hz_model_param) + 2.0 * deflen + strlen(name) + strlen(unit) + strlen(doc) +
                strlen(choices) + 256);
  const char* given = NULL;
  for (int i = 0; i < ld->nset; i++)
    if (strcmp(ld->sets[i].name, name) == 0) {
      given = ld->sets[i].value;
      ld->used[i] = 1;
    }
  hz_model_param p;
  memset(&p, 0, sizeof p);
  p.min = mn;
  p.max = mx;
  p.overridden = given != NULL;
  lua_getfield(L, 1, "default");
  if (dt == LUA_TNUMBER) {
    double v = lua_tonumber(L, -1), def = v;
    p.type = HZ_PARAM_NUMBER;
    char nb[40];
    if (given) { /* checked before anything is allocated: lfail does not return */
      char* end = NULL;
      errno = 0;
      v = strtod(given, &end);
      if (end == given || *end || errno == ERANGE || !isfinite(v))
        lfail(L, "param '%s' expects a number%s%s, got '%s'", name, *unit ? " in " : "",
                   unit, given);
    }
    if (whole && v != floor(v))
      lfail(L, "param '%s' expects a whole number, got '%s'", name,
            given ? given : hzu_fmt_double(v, nb, sizeof nb));
    if (v < mn || v > mx)
      lfail(L, "param '%s' = %g is out of range [%g, %g]%s%s", name, v, mn, mx,
                 *unit ? " " : "", unit);
    p.fallback = hzu_strdup(hzu_fmt_double(def, nb, sizeof nb));
    p.value = hzu_strdup(hzu_fmt_double(v, nb, sizeof nb));
    lua_pushnumber(L, v);
  } else if (dt == LUA_TBOOLEAN) {
    int v = lua_toboolean(L, -1);
    if (whole) lfail(L, "param '%s': 'integer' applies to numbers", name);
    p.type = HZ_PARAM_BOOL;
    p.fallback = hzu_strdup(v ? "true" : "false");
    if (given && parse_bool(given, &v)) {
      free(p.fallback);
      lfail(L, "param '%s' expects true or false, got '%s'", name, given);
    }
    p.value = hzu_strdup(v ? "true" : "false");
    lua_pushboolean(L, v);
  } else {
    const char* v = cstring(L, -1, what);
    if (whole) lfail(L, "param '%s': 'integer' applies to numbers", name);
    p.type = HZ_PARAM_STRING;
    const char* def = v;
    if (given) v = given;
    if (*choices && hzu_choice_index(choices, v) < 0)
      lfail(L, "param '%s' must be one of %s, got '%s'", name, choices, v);
    p.fallback = hzu_strdup(def);
    p.value = hzu_strdup(v);
    lua_pushstring(L, v);
  }
  p.name = hzu_strdup(name);
  p.unit = hzu_strdup(unit);
  p.doc = hzu_strdup(doc);
  p.choices = *choices ? hzu_strdup(choices) : NULL;
  if (hzu_reserve(&s->param, &s->capparam, s->nparam + 1, sizeof *s->param))
    lfail(L, "out of memory");
  s->param[s->nparam++] = p;
  return 1;
}

/* ---- element handles ----------------------------------------------------------------------- */

/* h.name is the element's name; any other key k gives the DOF name "<name>.k" */
static int handle_index(lua_State* L) {
  const char* k = cstring(L, 2, "a handle's key");
  if (!k) luaL_checkstring(L, 2);
  lua_pushliteral(L, "__name"); /* raw: the model can remove it, and __index is this function */
  lua_rawget(L, 1);
  if (strcmp(k, "name") == 0) return 1;
  const char* name = cstring(L, -1, "an element handle's name");
  lua_pushfstring(L, "%s.%s", name ? name : "?", k);
  return 1;
}

static int handle_tostring(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_pushliteral(L, "__name");
  lua_rawget(L, 1);
  return 1;
}

/* A DOF/body/element reference: a string, or a handle.  NULL if neither. */
static const char* ref_string(lua_State* L, int idx) {
  if (lua_type(L, idx) == LUA_TSTRING) return cstring(L, idx, "a DOF or element name");
  if (lua_istable(L, idx) && lua_getmetatable(L, idx)) {
    luaL_getmetatable(L, HANDLE_MT);
    int is = lua_rawequal(L, -1, -2);
    lua_pop(L, 2);
    if (is) {
      /* a raw field of the handle, which keeps the string alive; the model can change it */
      lua_pushliteral(L, "__name");
      lua_rawget(L, idx < 0 ? idx - 1 : idx);
      const char* s = cstring(L, -1, "an element handle's name");
      lua_pop(L, 1);
      return s;
    }
  }
  return NULL;
}

static void push_handle(lua_State* L, const char* name, const char* type) {
  lua_newtable(L);
  lua_pushstring(L, name);
  lua_setfield(L, -2, "__name");
  lua_pushstring(L, type);
  lua_setfield(L, -2, "__type");
  luaL_setmetatable(L, HANDLE_MT);
}

/* ---- element constructors ------------------------------------------------------------------ */

static void set_value(lua_State* L, hz_spec_elem* e, int k, const char* ename) {
  const hze_param* p = &e->type->params[k];
  hz_value* v = &e->val[k];
  int t = lua_type(L, -1);
  hz_error err = {0};
  char what[200];
  snprintf(what, sizeof what, "element '%s' (%s): parameter '%s'", ename, e->type->name, p->name);
#define BAD(what)                                                                              \
  lfail(L, "element '%s' (%s): parameter '%s' must be %s, got %s", ename, e->type->name, \
             p->name, what, luaL_typename(L, -1))
  switch (p->kind) {
    case HZE_REAL:
    case HZE_INT:
      if (t != LUA_TNUMBER) BAD(p->kind == HZE_INT ? "an integer" : "a number");
      if (hz_spec_set_real(e, k, lua_tonumber(L, -1), &err))
        lfail(L, "element '%s' (%s): parameter '%s' %s", ename, e->type->name, p->name,
                   err.msg);
      return;
    case HZE_BOOL:
      if (t != LUA_TBOOLEAN) BAD("true or false");
      v->num = lua_toboolean(L, -1);
      break;
    case HZE_ENUM: {
      if (t != LUA_TSTRING) BAD("a string");
      const char* c = cstring(L, -1, what);
      int i = hzu_choice_index(p->choices, c);
      if (i < 0)
        lfail(L, "element '%s' (%s): parameter '%s' must be one of %s, got '%s'", ename,
                   e->type->name, p->name, p->choices, c);
      v->num = i;
      break;
    }
    case HZE_DOF:
    case HZE_BODY: {
      const char* s = ref_string(L, -1);
      if (!s) BAD(p->kind == HZE_DOF ? "a DOF name" : "a body name or handle");
      free(v->str);
      v->str = hzu_strdup(s);
      break;
    }
    case HZE_REALS: {
      if (t == LUA_TNUMBER) {
        lua_newtable(L);
        lua_pushvalue(L, -2);
        lua_rawseti(L, -2, 1);
        lua_replace(L, -2);
      } else if (t != LUA_TTABLE) {
        BAD("a list of numbers");
      }
      int n = (int)list_len(L, -1, what, sizeof *v->arr);
      free(v->arr);
      v->arr = calloc((size_t)(n ? n : 1), sizeof *v->arr);
      v->n = v->arr ? n : 0;
      if (!v->arr) lfail(L, "out of memory");
      for (int i = 0; i < n; i++) {
        lua_geti(L, -1, i + 1);
        if (lua_type(L, -1) != LUA_TNUMBER)
          lfail(L, "element '%s' (%s): parameter '%s'[%d] must be a number", ename,
                     e->type->name, p->name, i + 1);
        v->arr[i] = lua_tonumber(L, -1);
        if (hz_spec_check_range(p, v->arr[i], &err))
          lfail(L, "element '%s' (%s): parameter '%s'[%d] %s", ename, e->type->name,
                     p->name, i + 1, err.msg);
        lua_pop(L, 1);
      }
      break;
    }
    case HZE_RECORDS: {
      if (t != LUA_TTABLE) BAD("a list of tables");
      int nf = p->nfields;
      /* n * nf in size_t: n is at most the list limit, so the product cannot overflow */
      int n = (int)list_len(L, -1, what, (size_t)nf * sizeof *v->arr);
      size_t cells = (size_t)n * (size_t)nf;
      free(v->arr);
      v->arr = calloc(cells ? cells : 1, sizeof *v->arr);
      v->n = v->arr ? n : 0;
      if (!v->arr) lfail(L, "out of memory");
      for (int i = 0; i < n; i++) {
        lua_geti(L, -1, i + 1);
        if (!lua_istable(L, -1))
          lfail(L, "element '%s' (%s): parameter '%s'[%d] must be a table", ename, e->type->name,
                p->name, i + 1);
        int rec = lua_gettop(L);
        /* unknown keys */
        lua_pushnil(L);
        while (lua_next(L, rec)) {
          lua_pop(L, 1);
          const char* key = lua_type(L, -1) == LUA_TSTRING ? cstring(L, -1, what) : "?";
          int found = 0;
          for (int f = 0; f < nf; f++) found |= strcmp(p->fields[f].name, key) == 0;
          if (!found) {
            lfail(L, "element '%s' (%s): parameter '%s'[%d]: unknown field '%s' (known: %s)",
                  ename, e->type->name, p->name, i + 1, key,
                  push_names(L, p->fields, nf, sizeof *p->fields, offsetof(hze_param, name)));
          }
        }
        for (int f = 0; f < nf; f++) {
          const hze_param* fp = &p->fields[f];
          double x = fp->def;
          lua_getfield(L, rec, fp->name);
          int ft = lua_type(L, -1);
          if (ft == LUA_TNIL) {
            if (fp->flags & HZE_REQUIRED)
              lfail(L, "element '%s' (%s): parameter '%s'[%d]: field '%s' is required (%s)", ename,
                    e->type->name, p->name, i + 1, fp->name, fp->doc ? fp->doc : "");
          } else if (fp->kind == HZE_ENUM) {
            x = ft == LUA_TSTRING ? hzu_choice_index(fp->choices, cstring(L, -1, what)) : -1;
            if (x < 0)
              lfail(L, "element '%s' (%s): parameter '%s'[%d]: field '%s' must be one of %s",
                    ename, e->type->name, p->name, i + 1, fp->name, fp->choices);
          } else if (fp->kind == HZE_BOOL) {
            if (ft != LUA_TBOOLEAN)
              lfail(L, "element '%s' (%s): parameter '%s'[%d]: field '%s' must be true or false",
                    ename, e->type->name, p->name, i + 1, fp->name);
            x = lua_toboolean(L, -1);
          } else {
            if (ft != LUA_TNUMBER)
              lfail(L, "element '%s' (%s): parameter '%s'[%d]: field '%s' must be a number",
                    ename, e->type->name, p->name, i + 1, fp->name);
            x = lua_tonumber(L, -1);
            if (hz_spec_check_range(fp, x, &err))
              lfail(L, "element '%s' (%s): parameter '%s'[%d]: field '%s' %s", ename,
                    e->type->name, p->name, i + 1, fp->name, err.msg);
          }
          v->arr[(size_t)i * (size_t)nf + (size_t)f] = x;
          lua_pop(L, 1);
        }
        lua_pop(L, 1);
      }
      break;
    }
    case HZE_STRINGS: {
      if (t == LUA_TSTRING) {
        lua_newtable(L);
        lua_pushvalue(L, -2);
        lua_rawseti(L, -2, 1);
        lua_replace(L, -2);
      } else if (t != LUA_TTABLE) {
        BAD("a list of strings");
      }
      /* a name list declares DOFs (body.dofs): each is charged what compile and a run's data
       * hold per DOF (names, maps, state and tolerance vectors: ~HZ_LUA_DOF_BYTES) */
      int n = (int)list_len(L, -1, what, sizeof *v->strs + HZ_LUA_DOF_BYTES);
      hz_value_free(v);
      v->strs = calloc((size_t)(n ? n : 1), sizeof *v->strs);
      v->n = v->strs ? n : 0;
      if (!v->strs) lfail(L, "out of memory");
      for (int i = 0; i < n; i++) {
        lua_geti(L, -1, i + 1);
        char item[300];
        snprintf(item, sizeof item, "%s[%d]", what, i + 1);
        const char* s = check_name(L, -1, item, HZ_NAME_IDENT);
        charge(L, (double)strlen(s) + 1);
        v->strs[i] = hzu_strdup(s);
        lua_pop(L, 1);
      }
      break;
    }
  }
#undef BAD
  v->set = 1;
}

static int l_element(lua_State* L) {
  const hze_type* type = lua_touserdata(L, lua_upvalueindex(1));
  loader* ld = get_loader(L);
  if (!lua_istable(L, 1))
    lfail(L, "%s: expects a table of parameters: %s{ ... }", type->name, type->name);
  lua_settop(L, 1);
  char autoname[96];
  lua_getfield(L, 1, "name");
  const char* name = lua_tostring(L, -1);
  if (lua_isnil(L, -1)) {
    snprintf(autoname, sizeof autoname, "%s_%d", type->name, ++ld->auto_id);
    name = autoname;
  } else {
    char what[96];
    snprintf(what, sizeof what, "%s: element name", type->name);
    name = check_name(L, -1, what, HZ_NAME_IDENT);
  }
  if (ld->spec->nelem >= ld->max_elements)
    limit_fail(L, "%s: the model has more than %ld elements (the limit; raise it with %s)", type->name,
          ld->max_elements, hzu_limit_env(HZU_LIM_ELEMENTS));
  charge(L, 2.0 * sizeof(hz_spec_elem) + (double)type->nparam * sizeof(hz_value) + strlen(name) + 64);
  char* src = caller_src(L);
  hz_spec_elem* e = hz_spec_add_element(ld->spec, type, name, src);
  free(src);
  if (!e) lfail(L, "out of memory");
  lua_pushnil(L);
  while (lua_next(L, 1)) { /* stack: tbl name key value */
    if (lua_type(L, -2) != LUA_TSTRING) lfail(L, "%s: keys must be names", type->name);
    const char* k = cstring(L, -2, type->name);
    if (strcmp(k, "name") == 0) {
      lua_pop(L, 1);
      continue;
    }
    int idx = -1;
    for (int i = 0; i < type->nparam; i++)
      if (strcmp(type->params[i].name, k) == 0) idx = i;
    if (idx < 0) {
      lfail(L, "element '%s' (%s): unknown parameter '%s' (known: %s)", name, type->name, k,
            push_names(L, type->params, type->nparam, sizeof *type->params, offsetof(hze_param, name)));
    }
    set_value(L, e, idx, name);
    lua_settop(L, 3); /* drop the value (and any temporary), keep the key */
  }
  for (int i = 0; i < type->nparam; i++)
    if ((type->params[i].flags & HZE_REQUIRED) && !e->val[i].set)
      lfail(L, "element '%s' (%s): parameter '%s' is required (%s)", name, type->name,
                 type->params[i].name, type->params[i].doc ? type->params[i].doc : "");
  /* layout: a body handle carries its `position`; an element taking that body as parameter P
   * and declaring a list parameter "P_position" gets it unless the model gave one */
  for (int i = 0; i < type->nparam; i++) {
    if (type->params[i].kind != HZE_BODY) continue;
    char key[96];
    snprintf(key, sizeof key, "%s_position", type->params[i].name);
    int j = 0;
    while (j < type->nparam && strcmp(type->params[j].name, key) != 0) j++;
    if (j == type->nparam || type->params[j].kind != HZE_REALS || e->val[j].set) continue;
    lua_getfield(L, 1, type->params[i].name);
    if (ref_string(L, -1) && lua_istable(L, -1)) {
      lua_pushstring(L, "position");
      lua_rawget(L, -2);
      if (lua_istable(L, -1)) set_value(L, e, j, name);
    }
    lua_settop(L, 1);
  }
  push_handle(L, name, type->name);
  lua_getfield(L, 1, "position"); /* bodies: h.position, the nominal centre */
  if (lua_istable(L, -1)) lua_setfield(L, -2, "position");
  else lua_pop(L, 1);
  return 1;
}

/* element("spring", {...}): the generic form, for types whose name clashes with a local */
static int l_element_generic(lua_State* L) {
  const char* tn = cstring(L, 1, "element type");
  if (!tn) tn = luaL_checkstring(L, 1);
  const hze_type* type = hz_find_type(tn);
  if (!type) lfail(L, "unknown element type '%s'", tn);
  lua_pushlightuserdata(L, (void*)type);
  lua_pushcclosure(L, l_element, 1);
  lua_pushvalue(L, 2);
  lua_call(L, 1, 1);
  return 1;
}

/* plugin "libfoo.so": load element types from the plugin path and define their constructors */
static int l_plugin(lua_State* L) {
  const char* name = cstring(L, 1, "plugin");
  if (!name) name = luaL_checkstring(L, 1);
  hz_error err = {0};
  if (hz_load_plugin(name, &err)) return lfail(L, "%s", err.msg);
  for (int i = 0; i < hz_type_count(); i++) {
    const hze_type* t = hz_type_at(i);
    lua_pushlightuserdata(L, (void*)t);
    lua_pushcclosure(L, l_element, 1);
    lua_setglobal(L, t->name);
  }
  return 0;
}

/* ---- channel{} and initial{} ------------------------------------------------------------ */

/* A channel is a column beside the time column "t" of every data file (CSV header, NPY columns,
 * HDF5 datasets, a sidecar's columns, `hertz analyze --channel`, Python's run dict): a channel
 * named like it would be read as the time. */
static void channel_name_free(lua_State* L, const char* name) {
  if (hz_spec_reserved_channel(name))
    lfail(L, "channel name '%s' is reserved for the time column of the data files: name the "
             "channel differently", name);
}

static int l_channel(lua_State* L) {
  static const char* keys[] = {"name", "dof", "quantity", "element", "output", NULL};
  loader* ld = get_loader(L);
  hz_spec* s = ld->spec;
  if (s->nchan >= ld->max_channels)
    limit_fail(L, "channel: the model has more than %ld channels (the limit; raise it with %s)",
          ld->max_channels, hzu_limit_env(HZU_LIM_CHANNELS));
  hz_spec_chan c;
  memset(&c, 0, sizeof c);
  if (lua_type(L, 1) == LUA_TSTRING) { /* channel("m1.x"): its displacement */
    const char* dof = check_name(L, 1, "channel name", HZ_NAME_FULL);
    channel_name_free(L, dof);
    c.name = hzu_strdup(dof);
    c.target = hzu_strdup(dof);
    c.kind = HZ_CHAN_DISP;
  } else {
    luaL_checktype(L, 1, LUA_TTABLE);
    check_keys(L, 1, "channel", keys);
    lua_getfield(L, 1, "dof");
    lua_getfield(L, 1, "element");
    const char* dof = ref_string(L, -2);
    const char* el = ref_string(L, -1);
    lua_getfield(L, 1, "name");
    const char* name = lua_isnil(L, -1) ? NULL : check_name(L, -1, "channel name", HZ_NAME_FULL);
    lua_getfield(L, 1, "quantity");
    const char* quantity = cstring(L, -1, "channel: quantity");
    lua_getfield(L, 1, "output"); /* the strings stay on the stack while they are used */
    const char* o = cstring(L, -1, "channel: output");
    /* the name, or the default one made of the DOF, or the element and output names */
    int named = 1;
    if (name)
      lua_pushstring(L, name);
    else if (quantity && strcmp(quantity, "energy") == 0 && !dof && !el)
      lua_pushstring(L, "energy");
    else if (dof)
      lua_pushstring(L, dof);
    else if (el && o)
      lua_pushfstring(L, "%s.%s", el, o);
    else
      lua_pushnil(L), named = 0;
    if (named && !name) check_name(L, -1, "channel name", HZ_NAME_FULL);
    if (named) channel_name_free(L, lua_tostring(L, -1));
    lua_pop(L, 1);
    if (quantity && strcmp(quantity, "energy") == 0 && !dof && !el) {
      c.kind = HZ_CHAN_ENERGY;
      c.target = hzu_strdup("");
      c.name = hzu_strdup(name ? name : "energy");
    } else if (!!dof == !!el) {
      lfail(L, "channel: give exactly one of 'dof' and 'element' (or quantity = \"energy\")");
    } else if (dof) {
      lua_getfield(L, 1, "quantity");
      const char* q = opt_text(L, -1, "channel: quantity", "displacement");
      int k = hzu_choice_index("displacement|velocity|acceleration", q);
      if (k < 0) k = hzu_choice_index("disp|vel|acc", q);
      if (k < 0)
        lfail(L, "channel: quantity must be displacement, velocity or acceleration, got '%s'", q);
      c.kind = k;
      c.target = hzu_strdup(dof);
      c.name = hzu_strdup(name ? name : dof);
    } else {
      if (!o) lfail(L, "channel: an element channel needs 'output'");
      c.kind = HZ_CHAN_ELEMENT;
      c.target = hzu_strdup(el);
      c.output = hzu_strdup(o);
      c.name = name ? hzu_strdup(name) : hzu_printf("%s.%s", el, o);
    }
  }
  double bytes = 2.0 * sizeof c + (c.name ? strlen(c.name) : 0) + (c.target ? strlen(c.target) : 0) +
                 (c.output ? strlen(c.output) : 0) + 64;
  if (over_budget(L, bytes)) {
    free(c.name), free(c.target), free(c.output);
    charge(L, bytes);
  }
  get_loader(L)->cmem += (size_t)bytes;
  c.src = caller_src(L);
  if (hzu_reserve(&s->chan, &s->capchan, s->nchan + 1, sizeof *s->chan))
    lfail(L, "out of memory");
  s->chan[s->nchan++] = c;
  return 0;
}

static int l_initial(lua_State* L) {
  static const char* keys[] = {"dof", "disp", "vel", NULL};
  hz_spec* s = get_loader(L)->spec;
  luaL_checktype(L, 1, LUA_TTABLE);
  check_keys(L, 1, "initial", keys);
  lua_getfield(L, 1, "dof");
  const char* dof = ref_string(L, -1);
  if (!dof) lfail(L, "initial: 'dof' (a DOF name) is required");
  hz_spec_init in;
  memset(&in, 0, sizeof in);
  lua_getfield(L, 1, "disp");
  lua_getfield(L, 1, "vel");
  in.has_q = !lua_isnil(L, -2);
  in.has_v = !lua_isnil(L, -1);
  in.q = opt_field_number(L, 1, "initial", "disp", 0.0, 0);
  in.v = opt_field_number(L, 1, "initial", "vel", 0.0, 0);
  in.dof = hzu_strdup(dof);
  charge(L, 2.0 * sizeof in + strlen(dof) + 64);
  in.src = caller_src(L);
  if (hzu_reserve(&s->init, &s->capinit, s->ninit + 1, sizeof *s->init))
    lfail(L, "out of memory");
  s->init[s->ninit++] = in;
  return 0;
}

/* ---- the sandbox ----------------------------------------------------------------------------- */

static int is_dir(const char* p) {
  struct stat st;
  return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/* A file the loader reads (the model, a module): a regular file (not a FIFO or a device that never
 * ends) of at most the memory limit, since parsing it runs no VM instruction. */
static int check_source(const char* path, size_t limit, char* why, size_t n) {
  struct stat st;
  if (stat(path, &st)) return snprintf(why, n, "cannot open model file: %s", strerror(errno)), 1;
  if (!S_ISREG(st.st_mode)) return snprintf(why, n, "not a regular file"), -1;
  if ((double)st.st_size > (double)limit)
    return snprintf(why, n, "%.0f MiB, above the model's memory limit (%zu MiB; raise it with %s)",
                    (double)st.st_size / 1048576.0, limit >> 20, hzu_limit_env(HZU_LIM_LUA_MEMORY_MB)),
           -1;
  return 0;
}

/* require "a.b": <folder>/a/b.lua in the first of the loader's library folders that has it (the
 * model tree's lib/, HERTZ_LUA_PATH, the installed library: lib_folders below).  The file must
 * resolve inside that folder (no symbolic link out of it). */
static int l_require(lua_State* L) {
  loader* ld = get_loader(L);
  size_t len;
  const char* name = luaL_checklstring(L, 1, &len);
  int ok = len > 0 && len <= HZ_NAME_MAX && name[0] != '.' && name[len - 1] != '.';
  for (size_t i = 0; ok && i < len; i++) {
    char c = name[i];
    ok = c == '_' || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (c == '.' && name[i + 1] != '.');
  }
  if (!ok) {
    char shown[256];
    lfail(L, "require: '%s' is not a module name (letters, digits, '_', and '.' between them; at "
             "most %d bytes)", hz_spec_escape(name, len, shown, sizeof shown), HZ_NAME_MAX);
  }
  lua_getfield(L, LUA_REGISTRYINDEX, "hertz.loaded");
  lua_getfield(L, -1, name);
  if (!lua_isnil(L, -1)) return 1;
  lua_pop(L, 1);
  char rel[HZ_NAME_MAX + 8];
  snprintf(rel, sizeof rel, "%s", name);
  for (char* c = rel; *c; c++)
    if (*c == '.') *c = '/';
  char path[4400], why[200];
  int found = -1;
  for (int i = 0; i < ld->nlib && found < 0; i++) {
    snprintf(path, sizeof path, "%s/%s.lua", ld->lib[i], rel);
    if (access(path, F_OK) == 0) found = i;
  }
  if (found < 0) {
    luaL_Buffer b; /* the message in Lua memory: lfail does not return */
    luaL_buffinit(L, &b);
    for (int i = 0; i < ld->nlib; i++) {
      if (i) luaL_addstring(&b, ", ");
      luaL_addstring(&b, ld->lib[i]);
    }
    if (!ld->nlib) luaL_addstring(&b, "no folder");
    luaL_pushresult(&b);
    const char* env = getenv("HERTZ_LUA_PATH");
    lfail(L, "require: no module '%s': %s.lua is not in %s (HERTZ_LUA_PATH %s); put it in a lib/ "
             "folder beside or above the model file, or add its folder to HERTZ_LUA_PATH "
             "(folders separated by ':')", name, rel, lua_tostring(L, -1),
          env && *env ? "is set" : "is not set");
  }
  char* real = realpath(path, NULL);
  size_t dl = strlen(ld->lib[found]);
  int inside = real && strncmp(real, ld->lib[found], dl) == 0 && real[dl] == '/';
  free(real);
  if (!inside) lfail(L, "require: %s resolves outside the library folder %s", path, ld->lib[found]);
  if (check_source(path, ld->mem_limit, why, sizeof why)) lfail(L, "require: %s: %s", path, why);
  if (luaL_loadfilex(L, path, "t") != LUA_OK) lua_error(L);
  /* modules share the model's sandboxed globals */
  lua_pushstring(L, name);
  lua_call(L, 1, 1);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    lua_pushboolean(L, 1);
  }
  lua_pushvalue(L, -1);
  lua_setfield(L, -3, name);
  return 1;
}

/* load(text [, chunkname [, mode [, env]]]): text only (a reader function or a binary chunk is
 * refused); the chunk name shows in every message as file:line, so it is a plain line of text */
static int l_load_text(lua_State* L) {
  size_t n;
  const char* s = luaL_checklstring(L, 1, &n);
  const char* chunk = "=(load)";
  if (!lua_isnoneornil(L, 2)) {
    chunk = cstring(L, 2, "load: chunk name");
    if (!chunk) luaL_checkstring(L, 2);
    for (const char* c = chunk; *c; c++)
      if ((unsigned char)*c < 0x20 || *c == 0x7f) lfail(L, "load: the chunk name has a control character");
  }
  const char* mode = lua_isnoneornil(L, 3) ? "t" : cstring(L, 3, "load: mode");
  if (!mode || !strchr(mode, 't')) {
    lua_pushnil(L);
    lua_pushstring(L, "load: binary chunks are not available in the sandbox (mode must include 't')");
    return 2;
  }
  int env = !lua_isnone(L, 4);
  if (luaL_loadbufferx(L, s, n, chunk, "t") != LUA_OK) {
    lua_pushnil(L);
    lua_insert(L, -2);
    return 2;
  }
  if (env) { /* the environment is the chunk's first upvalue, as in Lua's load */
    lua_pushvalue(L, 4);
    if (!lua_setupvalue(L, -2, 1)) lua_pop(L, 1);
  }
  return 1;
}

/* print(...): one tab-separated line to the print hook (hz_set_print_hook); the library itself
 * writes nothing */
static int l_print(lua_State* L) {
  int n = lua_gettop(L);
  luaL_Buffer buf;
  luaL_buffinit(L, &buf);
  for (int i = 1; i <= n; i++) {
    if (i > 1) luaL_addchar(&buf, '\t');
    luaL_tolstring(L, i, NULL);
    luaL_addvalue(&buf);
  }
  luaL_pushresult(&buf);
  hzu_model_print(lua_tostring(L, -1));
  return 0;
}

/* Reading an undefined global is an error: a typo in an element type, or a library the sandbox
 * does not offer (os, io), says so instead of failing later on a nil. */
static int strict_index(lua_State* L) {
  const char* k = lua_tostring(L, 2);
  static const char* banned[] = {"os", "io", "debug", "package", "dofile", "loadfile",
                                 "collectgarbage", NULL};
  for (int i = 0; k && banned[i]; i++)
    if (strcmp(k, banned[i]) == 0)
      return lfail(L, "'%s' is not available: model files run in a sandbox (no os, io, "
                        "debug, package; require only from the model library)", k);
  luaL_Buffer b; /* the list in Lua memory: lfail does not return */
  luaL_buffinit(L, &b);
  for (int i = 0; i < hz_type_count(); i++) {
    if (i) luaL_addstring(&b, ", ");
    luaL_addstring(&b, hz_type_at(i)->name);
  }
  luaL_pushresult(&b);
  char shown[256];
  size_t kl = 0;
  if (k) lua_tolstring(L, 2, &kl);
  return lfail(L, "'%s' is not defined (element types: %s)", k ? hz_spec_escape(k, kl, shown, sizeof shown) : "?",
               lua_tostring(L, -1));
}

/* ---- bounded C library functions ------------------------------------------------------------ */

/* Calls the wrapped library function (upvalue 1) with this call's arguments. */
static int forward(lua_State* L) {
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

/* string.rep runs n iterations and builds n * (len + len(sep)) bytes without a VM instruction:
 * both are bounded by the memory limit before it starts. */
static int bounded_rep(lua_State* L) {
  loader* ld = get_loader(L);
  check_clock(L, ld);
  size_t l, lsep;
  luaL_checklstring(L, 1, &l);
  lua_Integer n = luaL_checkinteger(L, 2);
  luaL_optlstring(L, 3, "", &lsep);
  if (n > 0 && (double)n * ((double)l + (double)lsep + 1.0) > (double)ld->mem_limit)
    limit_fail(L, "string.rep: %lld copies of %zu bytes exceed the model's memory limit (%zu MiB; raise "
             "it with %s)", (long long)n, l + lsep, ld->mem_limit >> 20,
          hzu_limit_env(HZU_LIM_LUA_MEMORY_MB));
  return forward(L);
}

/* Lua's matcher backtracks: with q quantifiers (* + - ?) a match attempt at one position can take
 * up to ~(L+1)^q steps on a subject of length L, and an unanchored search tries every position.
 * The estimate is checked before matching; patterns without special characters are plain
 * searches (linear) and always allowed. */
static double pattern_cost(const char* p, size_t pl, size_t len, int anchored_ok) {
  int star = 0, opt = 0, special = 0;
  int anchored = anchored_ok && pl > 0 && p[0] == '^';
  for (size_t i = 0; i < pl; i++) {
    char c = p[i];
    if (c == '%') { /* an escape: %a, %b xy (two more), %f[set] */
      special = 1;
      if (i + 1 < pl && p[i + 1] == 'b') i += 2;
      i++;
    } else if (c == '[') { /* a set: skip to its closing ']' */
      special = 1;
      i++;
      if (i < pl && p[i] == '^') i++;
      do {
        if (i < pl && p[i] == '%') i++;
        i++;
      } while (i < pl && p[i] != ']');
    } else if (c == '*' || c == '+' || c == '-') {
      star++, special = 1;
    } else if (c == '?') {
      opt++, special = 1;
    } else if (strchr("^$().", c)) {
      special = 1;
    }
  }
  if (!special) return (double)len * (double)(pl + 1);
  double per = pow((double)len + 1.0, star) * pow(2.0, opt) * ((double)len + (double)pl + 1.0);
  return anchored ? per : per * ((double)len + 1.0);
}

static int bounded_match(lua_State* L) {
  loader* ld = get_loader(L);
  check_clock(L, ld);
  int kind = (int)lua_tointeger(L, lua_upvalueindex(2)); /* 0 find, 1 match, 2 gmatch, 3 gsub */
  size_t len, pl;
  luaL_checklstring(L, 1, &len);
  const char* p = luaL_checklstring(L, 2, &pl);
  int plain = kind == 0 && lua_toboolean(L, 4);
  double cost = plain ? (double)len * (double)(pl + 1) : pattern_cost(p, pl, len, kind != 2);
  if (cost > HZ_LUA_PATTERN_STEPS) {
    static const char* names[] = {"find", "match", "gmatch", "gsub"};
    limit_fail(L, "string.%s: the pattern '%.40s' on a string of %zu bytes could take ~%.3g matching "
             "steps (the sandbox allows %.0e per call): use fewer quantifiers, a shorter string or "
             "a plain find", names[kind], p, len, cost, HZ_LUA_PATTERN_STEPS);
  }
  return forward(L);
}

/* Table functions loop in C over a length (luaL_len: __len can claim 2^62), or a range, calling
 * __index/__newindex each time; a C __index (rawlen, type) runs no VM instruction at all. */
static int bounded_table(lua_State* L) {
  loader* ld = get_loader(L);
  check_clock(L, ld);
  const char* name = lua_tostring(L, lua_upvalueindex(2));
  double n = 0;
  if (strcmp(name, "move") == 0) {
    lua_Integer f = luaL_checkinteger(L, 2), e = luaL_checkinteger(L, 3);
    n = (double)e - (double)f + 1;
  } else if (strcmp(name, "unpack") == 0 || strcmp(name, "concat") == 0) {
    int a = strcmp(name, "concat") == 0 ? 3 : 2; /* concat(t, sep, i, j), unpack(t, i, j) */
    lua_Integer i = luaL_optinteger(L, a, 1);
    lua_Integer j = lua_isnoneornil(L, a + 1) ? luaL_len(L, 1) : luaL_checkinteger(L, a + 1);
    n = (double)j - (double)i + 1;
  } else {
    luaL_checktype(L, 1, LUA_TTABLE);
    n = (double)luaL_len(L, 1);
  }
  if (n > (double)ld->max_list)
    limit_fail(L, "table.%s: %.0f entries exceed the limit of %ld (raise it with %s)", name, n,
          ld->max_list, hzu_limit_env(HZU_LIM_LIST));
  return forward(L);
}

static void wrap(lua_State* L, const char* lib, const char* fn, lua_CFunction w, int tag, const char* stag) {
  lua_getglobal(L, lib);
  lua_getfield(L, -1, fn);
  if (stag) lua_pushstring(L, stag);
  else lua_pushinteger(L, tag);
  lua_pushcclosure(L, w, 2);
  lua_setfield(L, -2, fn);
  lua_pop(L, 1);
}

static void bound_library(lua_State* L) {
  wrap(L, "string", "rep", bounded_rep, 0, NULL);
  static const char* pat[] = {"find", "match", "gmatch", "gsub"};
  for (int i = 0; i < 4; i++) wrap(L, "string", pat[i], bounded_match, i, NULL);
  static const char* tab[] = {"insert", "remove", "move", "concat", "unpack", "sort"};
  for (int i = 0; i < 6; i++) wrap(L, "table", tab[i], bounded_table, 0, tab[i]);
}

/* ---- protected calls and metatables ---------------------------------------------------------- */

/* After a protected call failed with `status`: a limit reached is raised again (loader.tripped) */
static void rethrow_limit(lua_State* L, int status) {
  loader* ld = get_loader(L);
  if (status == LUA_ERRMEM && !ld->tripped) ld->tripped = 2;
  if (ld->tripped == 1) {
    lua_pushstring(L, ld->trip_msg);
    lua_error(L);
  }
  if (ld->tripped == 2) {
    lua_pushliteral(L, "not enough memory");
    lua_error(L);
  }
}

/* pcall and xpcall as in Lua's base library, with rethrow_limit */
static int finish_pcall(lua_State* L, int status, lua_KContext extra) {
  if (status != LUA_OK && status != LUA_YIELD) {
    rethrow_limit(L, status);
    lua_pushboolean(L, 0);
    lua_pushvalue(L, -2);
    return 2;
  }
  return lua_gettop(L) - (int)extra;
}

static int l_pcall(lua_State* L) {
  luaL_checkany(L, 1);
  lua_pushboolean(L, 1);
  lua_insert(L, 1);
  int status = lua_pcallk(L, lua_gettop(L) - 2, LUA_MULTRET, 0, 0, finish_pcall);
  return finish_pcall(L, status, 0);
}

/* xpcall's message handler, around the model's (upvalue 1).  A limit is raised from the count
 * hook, and Lua calls the message handler before it unwinds the hook's frame: with hooks still
 * off.  The model's handler would run without any limit, so after a limit it is not called. */
static int guarded_handler(lua_State* L) {
  if (get_loader(L)->tripped) return 1;
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  return 1;
}

static int l_xpcall(lua_State* L) {
  int n = lua_gettop(L);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_pushvalue(L, 2);
  lua_pushcclosure(L, guarded_handler, 1);
  lua_replace(L, 2);
  lua_pushboolean(L, 1);
  lua_pushvalue(L, 1);
  lua_rotate(L, 3, 2);
  int status = lua_pcallk(L, n - 2, LUA_MULTRET, 2, 2, finish_pcall);
  return finish_pcall(L, status, 2);
}

static const char* SNAPSHOTS = "hertz.metatables";

/* setmetatable(t, mt) gives t a copy of mt's "__" fields, which the model cannot reach
 * (getmetatable(t) returns mt itself): checked once, here, it cannot change afterwards.  Refused:
 * - __gc: Lua runs finalizers with hooks off (at a collection and at lua_close), so no limit
 *   would hold inside one; a __gc = false set first and a function later counts too;
 * - __mode: the collector's work on weak tables runs no VM instruction either;
 * - a __call that is not a function: Lua follows a chain of callable tables in C, without end
 *   for a table whose __call is itself. */
static int l_setmetatable(lua_State* L) {
  loader* ld = get_loader(L);
  check_clock(L, ld);
  int t = lua_type(L, 2);
  luaL_checktype(L, 1, LUA_TTABLE);
  luaL_argexpected(L, t == LUA_TNIL || t == LUA_TTABLE, 2, "nil or table");
  lua_settop(L, 2);
  if (lua_getmetatable(L, 1)) { /* 3: the current one */
    lua_getfield(L, LUA_REGISTRYINDEX, SNAPSHOTS);
    lua_pushvalue(L, 3);
    int ours = lua_rawget(L, -2) != LUA_TNIL;
    lua_pushliteral(L, "__metatable");
    if (lua_rawget(L, 3) != LUA_TNIL && !ours) return luaL_error(L, "cannot change a protected metatable");
    lua_settop(L, 2);
  }
  if (t == LUA_TNIL) {
    lua_setmetatable(L, 1);
    return 1;
  }
  static const char* refused[] = {"__gc", "__mode"};
  for (int i = 0; i < 2; i++) {
    lua_pushstring(L, refused[i]);
    if (lua_rawget(L, 2) != LUA_TNIL)
      lfail(L, "setmetatable: '%s' is not available in the sandbox (%s run outside its limits)",
            refused[i], i ? "weak tables are cleared by the collector, whose work would" :
                            "finalizers would");
    lua_pop(L, 1);
  }
  lua_pushliteral(L, "__call");
  int ct = lua_rawget(L, 2);
  if (ct != LUA_TNIL && ct != LUA_TFUNCTION)
    lfail(L, "setmetatable: '__call' must be a function, got %s", lua_typename(L, ct));
  lua_pop(L, 1);
  lua_newtable(L); /* 3: the copy */
  long fields = 0;
  lua_pushnil(L);
  while (lua_next(L, 2)) {
    fields++;
    size_t kl = 0;
    const char* k = lua_type(L, -2) == LUA_TSTRING ? lua_tolstring(L, -2, &kl) : NULL;
    if (k && kl >= 2 && k[0] == '_' && k[1] == '_') {
      lua_pushvalue(L, -2);
      lua_insert(L, -2);
      lua_rawset(L, 3);
    } else {
      lua_pop(L, 1);
    }
  }
  spend(L, ld, fields);
  lua_pushliteral(L, "__metatable");
  if (lua_rawget(L, 3) == LUA_TNIL) { /* getmetatable(t) gives mt; t may get another one later */
    lua_pushliteral(L, "__metatable");
    lua_pushvalue(L, 2);
    lua_rawset(L, 3);
    lua_getfield(L, LUA_REGISTRYINDEX, SNAPSHOTS);
    lua_pushvalue(L, 3);
    lua_pushboolean(L, 1);
    lua_rawset(L, -3);
  }
  lua_settop(L, 3);
  lua_setmetatable(L, 1);
  lua_settop(L, 1);
  return 1;
}

/* The metatables the sandbox sets itself (strings', the globals', the handles') cannot be
 * reached: getmetatable gives `shown` instead (a string's: a table whose __index is `string`). */
static void protect_metatable(lua_State* L, int obj) {
  if (!lua_getmetatable(L, obj)) return;
  lua_pushliteral(L, "__metatable");
  lua_pushliteral(L, "__index");
  if (lua_rawget(L, -3) == LUA_TTABLE) {
    lua_newtable(L);
    lua_insert(L, -2);
    lua_setfield(L, -2, "__index");
  } else {
    lua_pop(L, 1);
    lua_pushboolean(L, 0);
  }
  lua_rawset(L, -3);
  lua_pop(L, 1);
}

static void open_sandbox(lua_State* L) {
  static const luaL_Reg libs[] = {{LUA_GNAME, luaopen_base},     {LUA_TABLIBNAME, luaopen_table},
                                  {LUA_STRLIBNAME, luaopen_string}, {LUA_MATHLIBNAME, luaopen_math},
                                  {LUA_UTF8LIBNAME, luaopen_utf8}, {NULL, NULL}};
  for (const luaL_Reg* l = libs; l->func; l++) {
    luaL_requiref(L, l->name, l->func, 1);
    lua_pop(L, 1);
  }
  static const char* removed[] = {"dofile", "loadfile", "collectgarbage", "require", NULL};
  for (int i = 0; removed[i]; i++) {
    lua_pushnil(L);
    lua_setglobal(L, removed[i]);
  }
  /* string.dump would hand out bytecode; load below only takes text anyway */
  lua_getglobal(L, "string");
  lua_pushnil(L);
  lua_setfield(L, -2, "dump");
  lua_pop(L, 1);
  bound_library(L);
  lua_pushcfunction(L, l_load_text);
  lua_setglobal(L, "load");
  static const luaL_Reg guarded[] = {
      {"pcall", l_pcall}, {"xpcall", l_xpcall}, {"setmetatable", l_setmetatable}, {NULL, NULL}};
  for (const luaL_Reg* r = guarded; r->func; r++) {
    lua_pushcfunction(L, r->func);
    lua_setglobal(L, r->name);
  }
  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, SNAPSHOTS);
  lua_pushliteral(L, "");
  protect_metatable(L, -1);
  lua_pop(L, 1);
  lua_pushcfunction(L, l_print);
  lua_setglobal(L, "print");
  lua_pushcfunction(L, l_require);
  lua_setglobal(L, "require");
  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, "hertz.loaded");

  luaL_newmetatable(L, HANDLE_MT);
  lua_pushcfunction(L, handle_index);
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, handle_tostring);
  lua_setfield(L, -2, "__tostring");
  lua_pushliteral(L, "hertz.element");
  lua_setfield(L, -2, "__metatable");
  lua_pop(L, 1);

  static const luaL_Reg dsl[] = {{"model", l_model},     {"param", l_param},
                                 {"simulation", l_simulation}, {"channel", l_channel},
                                 {"initial", l_initial}, {"element", l_element_generic},
                                 {"rpm", u_rpm},         {"mm", u_mm},
                                 {"um", u_um},           {"deg", u_deg},
                                 {"to_rpm", u_to_rpm},   {"plugin", l_plugin},
                                 {NULL, NULL}};
  for (const luaL_Reg* r = dsl; r->func; r++) {
    lua_pushcfunction(L, r->func);
    lua_setglobal(L, r->name);
  }
  for (int i = 0; i < hz_type_count(); i++) {
    const hze_type* t = hz_type_at(i);
    lua_pushlightuserdata(L, (void*)t);
    lua_pushcclosure(L, l_element, 1);
    lua_setglobal(L, t->name);
  }
  lua_pushglobaltable(L);
  lua_newtable(L);
  lua_pushcfunction(L, strict_index);
  lua_setfield(L, -2, "__index");
  lua_pushboolean(L, 0);
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, -2);
  lua_pop(L, 1);
}

static int msgh(lua_State* L) {
  if (!lua_isstring(L, 1))
    lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
  return 1;
}

#ifndef HZ_LUA_LIB_DIR
#define HZ_LUA_LIB_DIR "/usr/local/share/hertz/models/lib"
#endif
#define HZ_LUA_MAX_LIBS 32

static void add_lib(loader* ld, const char* dir, int must_exist) {
  if (ld->nlib >= HZ_LUA_MAX_LIBS || !*dir) return;
  char* real = realpath(dir, NULL);
  if (!real && must_exist) return;
  if (real && !is_dir(real)) {
    free(real);
    return;
  }
  if (!real) real = hzu_strdup(dir);
  for (int i = 0; real && i < ld->nlib; i++)
    if (strcmp(ld->lib[i], real) == 0) {
      free(real);
      return;
    }
  if (real) ld->lib[ld->nlib++] = real;
}

/* The folders require() searches, in order (docs/lua.md "Modules"):
 * 1. the model tree's library: lib/ of the nearest folder at or up to four above the model file's
 *    that has one, or its models/lib/ (a checkout of hertz lends its library to tests/ and
 *    examples/); never the filesystem root's /lib;
 * 2. each folder of HERTZ_LUA_PATH (separated by ':');
 * 3. the library installed with hertz: <prefix>/share/hertz/models/lib beside the program (or
 *    <program>/../models/lib, a build folder in a checkout) and the configured prefix's. */
static void lib_folders(loader* ld, const char* path) {
  char dir[4096], probe[4200];
  char* real = realpath(path, NULL);
  snprintf(dir, sizeof dir, "%s", real ? real : path);
  free(real);
  char* slash = strrchr(dir, '/');
  if (slash) *slash = 0;
  else snprintf(dir, sizeof dir, ".");
  for (int up = 0; up < 5 && *dir; up++) {
    snprintf(probe, sizeof probe, "%s/lib", dir);
    if (is_dir(probe)) break;
    snprintf(probe, sizeof probe, "%s/models/lib", dir);
    if (is_dir(probe)) break;
    *probe = 0;
    slash = strrchr(dir, '/');
    if (!slash || slash == dir) break; /* not the filesystem root */
    *slash = 0;
  }
  if (*probe) add_lib(ld, probe, 1);
  const char* env = getenv("HERTZ_LUA_PATH");
  for (const char* p = env ? env : ""; *p;) {
    size_t n = strcspn(p, ":");
    if (n && n < sizeof dir) {
      memcpy(dir, p, n);
      dir[n] = 0;
      add_lib(ld, dir, 0);
    }
    p += n + (p[n] == ':');
  }
  ssize_t len = readlink("/proc/self/exe", dir, sizeof dir - 1);
  if (len > 0) {
    dir[len] = 0;
    slash = strrchr(dir, '/');
    if (slash) *slash = 0;
    snprintf(probe, sizeof probe, "%s/../share/hertz/models/lib", dir);
    add_lib(ld, probe, 1);
    snprintf(probe, sizeof probe, "%s/../models/lib", dir);
    add_lib(ld, probe, 1);
  }
  add_lib(ld, HZ_LUA_LIB_DIR, 1);
}

static void free_libs(loader* ld) {
  for (int i = 0; i < ld->nlib; i++) free(ld->lib[i]);
  free(ld->lib);
}

/* A default model name from the file's stem: the characters names allow, '_' for the others */
static void stem_name(const char* path, char* out, size_t size) {
  const char* base = strrchr(path, '/');
  snprintf(out, size, "%s", base ? base + 1 : path);
  char* dot = strrchr(out, '.');
  if (dot && dot != out) *dot = 0;
  out[size < HZ_NAME_MAX + 1 ? size - 1 : HZ_NAME_MAX] = 0;
  for (char* c = out; *c; c++)
    if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
          *c == '_' || (c > out && strchr("-.:", *c))))
      *c = '_';
  if (!*out) snprintf(out, size, "model");
}

hz_spec* hz_load_lua(const char* path, const hz_override* sets, int nset, hz_error* err) {
  loader ld;
  memset(&ld, 0, sizeof ld);
  ld.mem_limit = (size_t)hzu_limit(HZU_LIM_LUA_MEMORY_MB) << 20;
  ld.instruction_limit = hzu_limit(HZU_LIM_LUA_MINSTR) * 1000000L;
  ld.seconds = (double)hzu_limit(HZU_LIM_LUA_SECONDS);
  ld.t_start = hzu_wall_seconds();
  ld.max_list = hzu_limit(HZU_LIM_LIST);
  ld.max_elements = hzu_limit(HZU_LIM_ELEMENTS);
  ld.max_channels = hzu_limit(HZU_LIM_CHANNELS);
  ld.sets = sets;
  ld.nset = nset;
  ld.used = calloc((size_t)(nset ? nset : 1), sizeof *ld.used);
  ld.lib = calloc(HZ_LUA_MAX_LIBS, sizeof *ld.lib);
  char stem[HZ_NAME_MAX + 1];
  stem_name(path, stem, sizeof stem);
  ld.spec = hz_spec_new(stem, path);
  if (!ld.used || !ld.spec || !ld.lib) {
    free(ld.used);
    free(ld.lib);
    hz_spec_free(ld.spec);
    hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    return NULL;
  }
  lib_folders(&ld, path);
  char why[200]; /* before opening it: a FIFO would block the open */
  int src = check_source(path, ld.mem_limit, why, sizeof why);
  if (src) {
    hzu_error(err, src > 0 ? HZ_ERR_IO : HZ_ERR_INPUT, "%s: %s", path, why);
    goto fail;
  }
  FILE* f = fopen(path, "r");
  if (!f) {
    hzu_error(err, HZ_ERR_IO, "%s: cannot open model file: %s", path, strerror(errno));
    goto fail;
  }
  fclose(f);
  lua_State* L = lua_newstate(bounded_alloc, &ld);
  if (!L) {
    hzu_error(err, HZ_ERR_MEMORY, "cannot create a Lua state");
    goto fail;
  }
  lua_pushlightuserdata(L, &ld);
  lua_setfield(L, LUA_REGISTRYINDEX, LOADER_KEY);
  open_sandbox(L);
  lua_sethook(L, count_hook, LUA_MASKCOUNT, HZ_LUA_HOOK_EVERY);
  lua_pushcfunction(L, msgh);
  int rc = luaL_loadfilex(L, path, "t");
  if (rc == LUA_OK) rc = lua_pcall(L, 0, 0, 1);
  if (ld.tripped == 2) rc = LUA_ERRMEM; /* a limit the model caught: its message, not the model's */
  if (rc == LUA_ERRMEM) {
    hzu_error(err, HZ_ERR_INPUT, "%s: the model exceeded its memory limit (%zu MiB); raise it with %s",
              path, ld.mem_limit >> 20, hzu_limit_env(HZU_LIM_LUA_MEMORY_MB));
    lua_close(L);
    goto fail;
  }
  if (rc != LUA_OK) {
    const char* msg = ld.tripped == 1 ? ld.trip_msg : lua_tostring(L, -1);
    hzu_error(err, HZ_ERR_INPUT, "%s", msg ? msg : "error in model");
    lua_close(L);
    goto fail;
  }
  lua_close(L);
  for (int i = 0; i < nset; i++)
    if (!ld.used[i]) {
      char* known = hzu_name_list_of(ld.spec->param, ld.spec->nparam, sizeof *ld.spec->param,
                                     offsetof(hz_model_param, name));
      hzu_error(err, HZ_ERR_INPUT, "set %s: the model declares no parameter '%s' (it has: %s)",
                sets[i].name, sets[i].name, known && *known ? known : "none");
      free(known);
      goto fail;
    }
  free(ld.used);
  free_libs(&ld);
  return ld.spec;
fail:
  free(ld.used);
  free_libs(&ld);
  hz_spec_free(ld.spec);
  return NULL;
}
