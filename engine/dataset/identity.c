/*
 * identity.c — what makes two sweeps the same sweep, so that a dataset folder holds one.
 *
 * A sweep's identity is a list of components, each a key and a readable value: the engine's
 * version, the model file's content (SHA-256) and its declared parameters, the seed, every fixed
 * override, the axes in order with all their values, the simulation settings, the measurement
 * chain and the label parameters.  The cases of a sweep are a function of these alone (random
 * axes are drawn from the seed when the file is read, each case's `seed` from the seed and the
 * case number), so two sweeps with the same components make the same cases, byte for byte.
 * Comments, key order and the file's name or folder do not count.
 *
 * dataset.yaml stores the components and the SHA-256 of them all; resuming into a folder whose
 * identity differs is refused with the components that differ, as they are there and here.
 * Values are kept to printable ASCII (other bytes as \xNN) so that they read back unchanged.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "dataset_impl.h"
#include "hertz_io.h"
#include "internal.h"
#include "yaml_doc.h"

/* ---- SHA-256 (FIPS 180-4) -------------------------------------------------------------------- */

typedef struct sha256 {
  uint32_t h[8];
  uint64_t len; /* bytes */
  unsigned char blk[64];
  size_t nblk;
} sha256;

static const uint32_t K[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

/* rotate right by n (1..31); the low bits are masked before the shift so that no bit is shifted
 * out (what UBSan's unsigned-shift-base check flags) */
static uint32_t ror(uint32_t x, int n) { return (x >> n) | ((x & ((1u << n) - 1u)) << (32 - n)); }

static void sha_block(sha256* s, const unsigned char* p) {
  uint32_t w[64];
  for (int i = 0; i < 16; i++)
    w[i] = (uint32_t)p[4 * i] << 24 | (uint32_t)p[4 * i + 1] << 16 | (uint32_t)p[4 * i + 2] << 8 |
           (uint32_t)p[4 * i + 3];
  for (int i = 16; i < 64; i++) {
    uint32_t s0 = ror(w[i - 15], 7) ^ ror(w[i - 15], 18) ^ (w[i - 15] >> 3);
    uint32_t s1 = ror(w[i - 2], 17) ^ ror(w[i - 2], 19) ^ (w[i - 2] >> 10);
    w[i] = w[i - 16] + s0 + w[i - 7] + s1;
  }
  uint32_t a = s->h[0], b = s->h[1], c = s->h[2], d = s->h[3], e = s->h[4], f = s->h[5],
           g = s->h[6], h = s->h[7];
  for (int i = 0; i < 64; i++) {
    uint32_t t1 = h + (ror(e, 6) ^ ror(e, 11) ^ ror(e, 25)) + ((e & f) ^ (~e & g)) + K[i] + w[i];
    uint32_t t2 = (ror(a, 2) ^ ror(a, 13) ^ ror(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
    h = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
  }
  s->h[0] += a, s->h[1] += b, s->h[2] += c, s->h[3] += d;
  s->h[4] += e, s->h[5] += f, s->h[6] += g, s->h[7] += h;
}

static void sha_init(sha256* s) {
  static const uint32_t h0[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  memcpy(s->h, h0, sizeof h0);
  s->len = 0;
  s->nblk = 0;
}

static void sha_add(sha256* s, const void* data, size_t n) {
  const unsigned char* p = data;
  s->len += n;
  while (n) {
    size_t take = 64 - s->nblk < n ? 64 - s->nblk : n;
    memcpy(s->blk + s->nblk, p, take);
    s->nblk += take, p += take, n -= take;
    if (s->nblk == 64) sha_block(s, s->blk), s->nblk = 0;
  }
}

/* the digest as 64 lowercase hex digits and a NUL */
static void sha_hex(sha256* s, char out[65]) {
  uint64_t bits = s->len * 8;
  unsigned char pad = 0x80, zero = 0, len[8];
  sha_add(s, &pad, 1);
  while (s->nblk != 56) sha_add(s, &zero, 1);
  for (int i = 0; i < 8; i++) len[i] = (unsigned char)(bits >> (56 - 8 * i));
  sha_add(s, len, 8);
  for (int i = 0; i < 8; i++) snprintf(out + 8 * i, 9, "%08x", (unsigned)s->h[i]);
}

/* ---- the components -------------------------------------------------------------------------- */

/* s as printable ASCII: other bytes and the backslash as \xNN */
static void put_ascii(hzd_buf* b, const char* s) {
  for (const unsigned char* c = (const unsigned char*)s; *c; c++) {
    if (*c >= 0x20 && *c < 0x7f && *c != '\\')
      hzd_put(b, (const char*)c, 1);
    else
      hzd_printf(b, "\\x%02x", *c);
  }
}

/* Appends component key = val (val's text moves into the list; val is left empty). */
static int add(hz_dataset* ds, int cap[2], const char* key, hzd_buf* val) {
  hzd_buf k = {0};
  put_ascii(&k, key);
  hzd_puts(&k, ""), hzd_puts(val, ""); /* both allocated, even when empty */
  int bad = k.oom || val->oom ||
            hzu_reserve(&ds->id_key, &cap[0], ds->nid + 1, sizeof *ds->id_key) ||
            hzu_reserve(&ds->id_val, &cap[1], ds->nid + 1, sizeof *ds->id_val);
  if (bad) {
    free(k.s), free(val->s);
  } else {
    ds->id_key[ds->nid] = k.s;
    ds->id_val[ds->nid] = val->s;
    ds->nid++;
  }
  memset(val, 0, sizeof *val);
  return bad ? -1 : 0;
}

static void put_num(hzd_buf* b, double v, const char* unset) {
  char t[40];
  if (v > 0)
    hzd_puts(b, hzu_fmt_double(v, t, sizeof t));
  else
    hzd_puts(b, unset);
}

/* A parameter's value as the case resolves it: a number parameter's value as the number it
 * reads as (1e4, 10000 and 10000.0 are one value), any other as its text. */
static const char* resolved(const hz_dataset* ds, const char* param, const char* v, char* buf,
                            size_t n) {
  for (int i = 0; i < ds->nparam; i++)
    if (strcmp(ds->param[i], param) == 0 && ds->ptype[i] == HZ_PARAM_NUMBER) {
      char* end = NULL;
      double x = strtod(v, &end);
      if (end != v && !*end && isfinite(x)) return hzu_fmt_double(x, buf, n);
    }
  return v;
}

/* A list of values: all of them while short, else the first ones and the SHA-256 of all. */
static void put_list(const hz_dataset* ds, const char* param, hzd_buf* b, char* const* v, int n) {
  sha256 h;
  sha_init(&h);
  hzd_buf all = {0};
  for (int i = 0; i < n; i++) {
    char num[40];
    const char* x = param ? resolved(ds, param, v[i], num, sizeof num) : v[i];
    if (i) hzd_puts(&all, ", ");
    put_ascii(&all, x);
    sha_add(&h, x, strlen(x) + 1);
  }
  if (all.oom) {
    b->oom = 1;
  } else if (all.len <= 160) {
    hzd_printf(b, "[%s]", all.s ? all.s : "");
  } else {
    char hex[65];
    sha_hex(&h, hex);
    size_t cut = 120;
    while (cut > 0 && all.s[cut] != ',') cut--;
    hzd_printf(b, "[%.*s, ... (%d values, sha256 %s)]", (int)cut, all.s, n, hex);
  }
  free(all.s);
}

int hzd_identity_build(hz_dataset* ds, const hz_spec* spec, hz_error* err) {
  const hz_sweep* sw = ds->sw;
  int cap[2] = {0, 0}, bad = 0;
  hzd_buf v = {0};
  hzd_puts(&v, HZ_VERSION);
  bad |= add(ds, cap, "hertz", &v);
  /* the model file's content: its path may change, what it says may not */
  FILE* f = fopen(sw->model, "rb");
  if (!f)
    return hzu_error(err, HZ_ERR_IO, "%s: cannot read %s: %s", sw->path, sw->model,
                     strerror(errno));
  sha256 h;
  sha_init(&h);
  unsigned char chunk[8192];
  size_t got, total = 0;
  while ((got = fread(chunk, 1, sizeof chunk, f)) > 0) sha_add(&h, chunk, got), total += got;
  int rerr = ferror(f);
  fclose(f);
  if (rerr) return hzu_error(err, HZ_ERR_IO, "%s: cannot read %s", sw->path, sw->model);
  char hex[65];
  sha_hex(&h, hex);
  const char* base = strrchr(sw->model, '/');
  hzd_printf(&v, "sha256 %s (", hex);
  put_ascii(&v, base ? base + 1 : sw->model);
  hzd_printf(&v, ", %zu bytes)", total);
  bad |= add(ds, cap, "model", &v);
  /* what it declares, the libraries it requires included */
  sha_init(&h);
  for (int i = 0; i < spec->nparam; i++) {
    const hz_model_param* p = &spec->param[i];
    char lim[96];
    snprintf(lim, sizeof lim, "%d|%.17g|%.17g", (int)p->type, p->min, p->max);
    const char* parts[] = {p->name, p->fallback, p->unit, p->choices ? p->choices : "", lim};
    for (int k = 0; k < 5; k++)
      sha_add(&h, parts[k] ? parts[k] : "", strlen(parts[k] ? parts[k] : "") + 1);
  }
  sha_hex(&h, hex);
  hzd_printf(&v, "%d declared, sha256 %s", spec->nparam, hex);
  bad |= add(ds, cap, "parameters", &v);
  hzd_printf(&v, "%llu", (unsigned long long)sw->seed);
  bad |= add(ds, cap, "seed", &v);
  for (int i = 0; i < sw->nset; i++) {
    char *key = hzu_printf("set.%s", sw->set_name[i]), num[40];
    put_ascii(&v, resolved(ds, sw->set_name[i], sw->set_value[i], num, sizeof num));
    bad |= !key || add(ds, cap, key, &v);
    free(key);
  }
  for (int a = 0; a < sw->naxis; a++) {
    if (a) hzd_puts(&v, ", ");
    put_ascii(&v, sw->axis[a].name);
  }
  if (!sw->naxis) hzd_puts(&v, "none");
  bad |= add(ds, cap, "axes", &v); /* their order numbers the cases */
  for (int a = 0; a < sw->naxis; a++) {
    char* key = hzu_printf("axes.%s", sw->axis[a].name);
    put_list(ds, sw->axis[a].name, &v, sw->axis[a].values, sw->axis[a].n);
    bad |= !key || add(ds, cap, key, &v);
    free(key);
  }
  /* sim.t_end and its older spelling sim.duration are one field; the key keeps the older name so
   * that folders written before stay resumable */
  const char* nk[4] = {"sim.settle", "sim.duration", "sim.fs", "sim.rtol"};
  const double nv[4] = {sw->settle, sw->duration, sw->fs, sw->rtol};
  for (int i = 0; i < 4; i++) {
    put_num(&v, nv[i], "model default");
    bad |= add(ds, cap, nk[i], &v);
  }
  hzd_puts(&v, sw->solver >= 0 ? hz_solver_name((hz_solver)sw->solver) : "model default");
  bad |= add(ds, cap, "sim.solver", &v);
  hzd_puts(&v, sw->linsol >= 0 ? hz_linsol_name((hz_linsol)sw->linsol) : "model default");
  bad |= add(ds, cap, "sim.linsol", &v);
  if (sw->nchan)
    put_list(ds, NULL, &v, sw->chan, sw->nchan);
  else
    hzd_puts(&v, "all");
  bad |= add(ds, cap, "sim.channels", &v);
  char t1[40], t2[40], t3[40];
  if (sw->noise) hzd_printf(&v, "snr_db %s, ", hzu_fmt_double(sw->snr_db, t1, sizeof t1));
  if (sw->noise_rms > 0) hzd_printf(&v, "rms %s, ", hzu_fmt_double(sw->noise_rms, t1, sizeof t1));
  static const char* colors[] = {"white", "pink", "band"};
  if (sw->noise || sw->noise_rms > 0)
    hzd_printf(&v, "%s %s..%s Hz, ",
               colors[sw->noise_color >= 0 && sw->noise_color < 3 ? sw->noise_color : 0],
               hzu_fmt_double(sw->noise_lo, t2, sizeof t2),
               hzu_fmt_double(sw->noise_hi, t3, sizeof t3));
  else
    hzd_puts(&v, "the model's floor, ");
  hzd_printf(&v, "seed %llu", (unsigned long long)sw->noise_seed);
  bad |= add(ds, cap, "noise", &v);
  if (sw->adc_bits > 0)
    hzd_printf(&v, "%d bits over %s", sw->adc_bits, hzu_fmt_double(sw->adc_range, t1, sizeof t1));
  else
    hzd_puts(&v, "none");
  bad |= add(ds, cap, "adc", &v);
  if (sw->band)
    hzd_printf(&v, "%s..%s Hz", hzu_fmt_double(sw->band_lo, t1, sizeof t1),
               hzu_fmt_double(sw->band_hi, t2, sizeof t2));
  else
    hzd_puts(&v, "none");
  bad |= add(ds, cap, "sensor_band", &v);
  int nl = 0;
  for (int i = 0; i < ds->nparam; i++)
    if (ds->is_label[i]) {
      if (nl++) hzd_puts(&v, ", ");
      put_ascii(&v, ds->param[i]);
    }
  if (!nl) hzd_puts(&v, "none");
  bad |= add(ds, cap, "labels", &v);
  free(v.s);
  if (bad) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  /* the identity: the hash of every component */
  sha_init(&h);
  for (int i = 0; i < ds->nid; i++) {
    sha_add(&h, ds->id_key[i], strlen(ds->id_key[i]) + 1);
    sha_add(&h, ds->id_val[i], strlen(ds->id_val[i]) + 1);
  }
  sha_hex(&h, ds->id_hex);
  return 0;
}

/* a YAML double-quoted scalar of printable ASCII */
static void put_quoted(hzd_buf* b, const char* s) {
  hzd_puts(b, "\"");
  for (const char* c = s; *c; c++) {
    if (*c == '"' || *c == '\\') hzd_puts(b, "\\");
    hzd_put(b, c, 1);
  }
  hzd_puts(b, "\"");
}

void hzd_identity_yaml(const hz_dataset* ds, hzd_buf* b) {
  hzd_printf(b, "identity: %s\n", ds->id_hex);
  hzd_puts(b,
           "# what the identity is the SHA-256 of; a run into this folder resumes only the same "
           "sweep\n");
  hzd_puts(b, "sweep:\n");
  for (int i = 0; i < ds->nid; i++) {
    /* YAML limits a simple key to 1024 characters: a longer one (a parameter's long name) is
     * written as an explicit key */
    int explicit_key = strlen(ds->id_key[i]) > 512;
    hzd_puts(b, explicit_key ? "  ? " : "  ");
    put_quoted(b, ds->id_key[i]);
    hzd_puts(b, explicit_key ? "\n  : " : ": ");
    put_quoted(b, ds->id_val[i]);
    hzd_puts(b, "\n");
  }
}

/* at most n bytes of s, with "..." when cut */
static void put_short(hzd_buf* b, const char* s, size_t n) {
  if (strlen(s) <= n) {
    hzd_puts(b, s);
  } else {
    hzd_put(b, s, n);
    hzd_puts(b, "...");
  }
}

int hzd_too_big(const char* path, hz_error* err) {
  struct stat st;
  long mb = hzu_limit(HZU_LIM_DATA_MB);
  if (stat(path, &st) == 0 && st.st_size > (off_t)mb * 1048576)
    return hzu_error(err, HZ_ERR_INPUT,
                     "%s: %lld bytes, above the limit of %ld MiB for a file read "
                     "back (raise it with %s)",
                     path, (long long)st.st_size, mb, hzu_limit_env(HZU_LIM_DATA_MB));
  return 0;
}

int hzd_identity_check(const hz_dataset* ds, const char* path, int merging, hz_error* err) {
  if (hzd_too_big(path, err)) return err && err->code ? err->code : HZ_ERR_INPUT;
  FILE* f = fopen(path, "rb");
  if (!f) return hzu_error(err, HZ_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
  yaml_parser_t p;
  yaml_document_t doc;
  yaml_parser_initialize(&p);
  yaml_parser_set_input_file(&p, f);
  int loaded = yaml_parser_load(&p, &doc);
  yaml_node_t* root = loaded ? yaml_document_get_root_node(&doc) : NULL;
  int rc = 0;
  const char* id = root ? hz_yaml_scalar(hz_yaml_get(&doc, root, "identity")) : NULL;
  yaml_node_t* comp = root ? hz_yaml_get(&doc, root, "sweep") : NULL;
  if (!loaded) {
    rc = hzu_error(err, HZ_ERR_INPUT, "%s: not YAML (line %zu: %s)", path, p.problem_mark.line + 1,
                   p.problem ? p.problem : "?");
  } else if (!root || root->type != YAML_MAPPING_NODE) {
    rc = hzu_error(err, HZ_ERR_INPUT, "%s: not a dataset description (not a YAML mapping)", path);
  } else if (!id) {
    rc = -1; /* made before datasets had an identity: the caller decides */
  } else if (strcmp(id, ds->id_hex) != 0) {
    /* name what differs: the components there and here */
    hzd_buf m = {0};
    int ndiff = 0;
    for (int i = 0; i < ds->nid; i++) {
      const char* there = comp ? hz_yaml_scalar(hz_yaml_get(&doc, comp, ds->id_key[i])) : NULL;
      if (there && strcmp(there, ds->id_val[i]) == 0) continue;
      if (ndiff < 2) {
        hzd_puts(&m, ndiff ? "; " : "");
        hzd_printf(&m, "%s is ", ds->id_key[i]);
        put_short(&m, there ? there : "(not given)", 150);
        hzd_puts(&m, " there, ");
        put_short(&m, ds->id_val[i], 150);
        hzd_puts(&m, " in this sweep");
      } else {
        hzd_printf(&m, "%s%s", ndiff == 2 ? "; and " : ", ", ds->id_key[i]);
      }
      ndiff++;
    }
    for (yaml_node_pair_t* kv =
             comp && comp->type == YAML_MAPPING_NODE ? comp->data.mapping.pairs.start : NULL;
         kv && kv < comp->data.mapping.pairs.top; kv++) { /* there, not here */
      const char* k = hz_yaml_scalar(yaml_document_get_node(&doc, kv->key));
      int here = 0;
      for (int i = 0; k && i < ds->nid; i++) here |= strcmp(ds->id_key[i], k) == 0;
      if (!k || here) continue;
      if (ndiff < 2)
        hzd_printf(&m, "%s%s is set there, not in this sweep", ndiff ? "; " : "", k);
      else
        hzd_printf(&m, "%s%s", ndiff == 2 ? "; and " : ", ", k);
      ndiff++;
    }
    if (ndiff > 2) hzd_puts(&m, ndiff == 3 ? " differs" : " differ");
    if (!ndiff)
      hzd_puts(&m, "its identity differs, its components do not (an edited dataset.yaml?)");
    if (merging)
      rc = hzu_error(err, HZ_ERR_INPUT,
                     "%s: its cases were run by another sweep than its sweep.yaml and its model "
                     "give now (the model file changed?), so they cannot be merged: %s",
                     ds->dir, m.s ? m.s : "out of memory");
    else
      rc = hzu_error(err, HZ_ERR_INPUT,
                     "%s holds the dataset of another sweep, so this one cannot resume there: %s; "
                     "write this sweep to another folder",
                     ds->dir, m.s ? m.s : "out of memory");
    free(m.s);
  }
  if (loaded) yaml_document_delete(&doc);
  yaml_parser_delete(&p);
  fclose(f);
  return rc;
}

int hzd_has_records(const char* dir) {
  DIR* d = opendir(dir);
  if (!d) return 0;
  struct dirent* e;
  int found = 0;
  while (!found && (e = readdir(d))) {
    size_t n = strlen(e->d_name);
    found = strncmp(e->d_name, "case_", 5) == 0 && n > 4 && strcmp(e->d_name + n - 4, ".rec") == 0;
  }
  closedir(d);
  return found;
}
