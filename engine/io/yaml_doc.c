/*
 * yaml_doc.c — the engine's libyaml document helpers (yaml_doc.h): key look-up, scalar text and
 * the unknown-key check that the sweep file and the sidecar reader share.
 */
#include <stdlib.h>
#include <string.h>

#include "util.h"
#include "yaml_doc.h"

yaml_node_t* hz_yaml_get(yaml_document_t* doc, yaml_node_t* map, const char* key) {
  if (!map || map->type != YAML_MAPPING_NODE) return NULL;
  for (yaml_node_pair_t* p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
    yaml_node_t* k = yaml_document_get_node(doc, p->key);
    if (k && k->type == YAML_SCALAR_NODE && strcmp((char*)k->data.scalar.value, key) == 0)
      return yaml_document_get_node(doc, p->value);
  }
  return NULL;
}

const char* hz_yaml_scalar(yaml_node_t* n) {
  return n && n->type == YAML_SCALAR_NODE ? (const char*)n->data.scalar.value : NULL;
}

yaml_node_t* hz_yaml_unknown_key(yaml_document_t* doc, yaml_node_t* map, const char* const* keys,
                                 char** known) {
  if (!map || map->type != YAML_MAPPING_NODE) return NULL;
  for (yaml_node_pair_t* kv = map->data.mapping.pairs.start; kv < map->data.mapping.pairs.top; kv++) {
    yaml_node_t* k = yaml_document_get_node(doc, kv->key);
    const char* ks = hz_yaml_scalar(k);
    int ok = 0;
    for (int i = 0; ks && keys[i]; i++) ok |= strcmp(keys[i], ks) == 0;
    if (!ok) {
      if (known) *known = hzu_name_list(keys, -1);
      return k;
    }
  }
  return NULL;
}
