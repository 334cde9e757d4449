/*
 * test_channel_sources.c — the sidecar's channels[].source is what the model declares, for every
 * channel of every shipped model (every .lua file of models/ and models/examples/).
 *
 * Each model is loaded, compiled and run for a few samples; its sidecar is written and read back
 * with libyaml.  The expected source of each channel comes from the model's own declaration (the
 * spec's channel{element=, output=} or channel{dof=}), not from a list written here: an element
 * channel names its element, a DOF channel its DOF, the energy channel "model", and a model
 * without channel{} stores every DOF under its own name.
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <yaml.h>

#include "hertz_io.h"
#include "internal.h"
#include "test_util.h"

static const char* scalar_of(yaml_document_t* doc, yaml_node_t* map, const char* key) {
  if (!map || map->type != YAML_MAPPING_NODE) return NULL;
  for (yaml_node_pair_t* p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
    yaml_node_t* k = yaml_document_get_node(doc, p->key);
    yaml_node_t* v = yaml_document_get_node(doc, p->value);
    if (k->type == YAML_SCALAR_NODE && strcmp((char*)k->data.scalar.value, key) == 0)
      return v->type == YAML_SCALAR_NODE ? (const char*)v->data.scalar.value : NULL;
  }
  return NULL;
}

static yaml_node_t* node_of(yaml_document_t* doc, yaml_node_t* map, const char* key) {
  for (yaml_node_pair_t* p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
    yaml_node_t* k = yaml_document_get_node(doc, p->key);
    if (k->type == YAML_SCALAR_NODE && strcmp((char*)k->data.scalar.value, key) == 0)
      return yaml_document_get_node(doc, p->value);
  }
  return NULL;
}

/* What the model declares as the source of channel `name`. */
static const char* declared_source(const hz_spec* s, const char* name, int kind) {
  if (kind == HZ_CHAN_ENERGY) return "model";
  for (int i = 0; i < s->nchan; i++)
    if (strcmp(s->chan[i].name, name) == 0) return s->chan[i].target;
  return s->nchan == 0 ? name : NULL; /* no channel{}: every DOF, named after it */
}

static int check_model(const char* path) {
  hz_error err = {0};
  hz_spec* s = hz_load_lua(path, NULL, 0, &err);
  hz_model* m = s ? hz_compile(s, &err) : NULL;
  hz_data* d = m ? hz_data_new(m, &err) : NULL;
  CHECK(d != NULL, "%s: %s", path, err.msg);
  if (!d) return hz_model_free(m), hz_spec_free(s), 0;
  hz_options o;
  hz_options_default(&o, m);
  o.settle = 0;
  o.t_end = 5.0 / o.fs; /* a few samples: the labels do not depend on the signal */
  int rc = hz_run(m, d, &o, NULL, NULL, &err);
  CHECK(rc == 0, "%s: run: %s", path, err.msg);
  char side[] = "/tmp/hz_sources_XXXXXX";
  int fd = mkstemp(side);
  if (fd >= 0) close(fd);
  rc = fd < 0 ? 1 : hz_write_sidecar(side, "x.csv", HZ_FORMAT_CSV, m, &o, d, &err);
  CHECK(rc == 0, "%s: sidecar: %s", path, err.msg);
  FILE* f = rc ? NULL : fopen(side, "rb");
  yaml_parser_t p;
  yaml_document_t doc;
  yaml_parser_initialize(&p);
  int loaded = 0;
  if (f) {
    yaml_parser_set_input_file(&p, f);
    loaded = yaml_parser_load(&p, &doc);
  }
  CHECK(loaded, "%s: the sidecar does not parse", path);
  int checked = 0;
  if (loaded) {
    yaml_node_t* root = yaml_document_get_root_node(&doc);
    yaml_node_t* ch = root ? node_of(&doc, root, "channels") : NULL;
    CHECK(ch && ch->type == YAML_SEQUENCE_NODE, "%s: no channels list", path);
    int k = 0;
    for (yaml_node_item_t* it = ch ? ch->data.sequence.items.start : NULL;
         ch && it < ch->data.sequence.items.top; it++, k++) {
      yaml_node_t* c = yaml_document_get_node(&doc, *it);
      const char* name = scalar_of(&doc, c, "name");
      const char* src = scalar_of(&doc, c, "source");
      CHECK(k < m->nchan && name && strcmp(name, m->chan_name[k]) == 0, "%s: channel %d is '%s'",
            path, k, name ? name : "?");
      const char* want = k < m->nchan ? declared_source(s, m->chan_name[k], m->chan_kind[k]) : NULL;
      CHECK(want && src && strcmp(src, want) == 0, "%s: channel '%s': source '%s', declared '%s'",
            path, name ? name : "?", src ? src : "?", want ? want : "?");
      checked++;
    }
    CHECK(checked == m->nchan && checked > 0, "%s: %d of %d channels in the sidecar", path, checked,
          m->nchan);
    yaml_document_delete(&doc);
  }
  yaml_parser_delete(&p);
  if (f) fclose(f);
  unlink(side);
  int elem = 0;
  for (int k = 0; k < m->nchan; k++) elem += m->chan_kind[k] == HZ_CHAN_ELEMENT;
  printf("  %-44s %d channels (%d of elements) checked against the model's declarations\n",
         strrchr(path, '/') + 1, checked, elem);
  hz_data_free(d);
  hz_model_free(m);
  hz_spec_free(s);
  return elem;
}

static int by_name(const void* a, const void* b) {
  return strcmp(*(char* const*)a, *(char* const*)b);
}

int main(void) {
  const char* dirs[] = {"models", "models/examples"};
  int nmodel = 0, nelem = 0;
  for (int di = 0; di < 2; di++) {
    DIR* dir = opendir(hzt_path(dirs[di]));
    CHECK(dir != NULL, "cannot list %s", dirs[di]);
    char* names[64];
    int n = 0;
    struct dirent* e;
    while (dir && (e = readdir(dir)) && n < 64) {
      size_t len = strlen(e->d_name);
      if (len > 4 && strcmp(e->d_name + len - 4, ".lua") == 0) names[n++] = strdup(e->d_name);
    }
    if (dir) closedir(dir);
    qsort(names, (size_t)n, sizeof *names, by_name);
    for (int i = 0; i < n; i++) {
      char rel[512];
      snprintf(rel, sizeof rel, "%s/%s", dirs[di], names[i]);
      nelem += check_model(hzt_path(rel));
      nmodel++;
      free(names[i]);
    }
  }
  /* the shipped set: 4 models and 3 examples; the gearboxes and planetary sets have element
   * channels (mesh forces, bearing forces, torques), which are the ones a wrong search names */
  CHECK(nmodel >= 7, "%d shipped models found", nmodel);
  CHECK(nelem >= 10, "%d element channels over all models", nelem);
  return hzt_finish();
}
