/*
 * yaml_doc.h — the engine's libyaml document helpers (the sweep file and the sidecar reader use
 * them).  They depend on libyaml alone, so that neither reader depends on the other.
 */
#ifndef HZ_YAML_DOC_H
#define HZ_YAML_DOC_H

#include <yaml.h>

#include "hertz.h"

/* The value node of `key` in mapping node `map`, or NULL. */
yaml_node_t* hz_yaml_get(yaml_document_t* doc, yaml_node_t* map, const char* key);
/* The scalar's text, or NULL when n is absent or not a scalar. */
const char* hz_yaml_scalar(yaml_node_t* n);
/* The first key of mapping `map` that is not in `keys` (NULL-terminated), or NULL when all are
 * known; *known (if given) gets "a, b, c" of the keys (malloc'ed) when one is not. */
yaml_node_t* hz_yaml_unknown_key(yaml_document_t* doc, yaml_node_t* map, const char* const* keys,
                                 char** known);

#endif
