/*
 * elements.c — `hertz elements [--plugin NAME]... [TYPE]`: the element types and their parameters.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* The default as a model would write it: "-" when there is none (required, even only in some
 * configurations, or a DOF, a body, a list); an enum's word; true/false; a number with %g ("inf"
 * reads "none" for a backlash). */
static void fmt_default(const hze_param* p, char* out, size_t n) {
  snprintf(out, n, "-");
  if (p->flags & (HZE_REQUIRED | HZE_REQUIRED_WHEN)) return;
  switch (p->kind) {
    case HZE_REAL:
    case HZE_INT:
      if (isinf(p->def)) snprintf(out, n, "%s", p->def > 0 ? "inf" : "-inf");
      else snprintf(out, n, "%.6g", p->def);
      break;
    case HZE_BOOL: snprintf(out, n, "%s", p->def != 0 ? "true" : "false"); break;
    case HZE_ENUM: { /* the word at index def of "a|b|c" */
      const char* w = p->choices;
      for (int k = 0; w && k < (int)p->def; k++) {
        w = strchr(w, '|');
        if (w) w++;
      }
      if (w) snprintf(out, n, "%.*s", (int)strcspn(w, "|"), w);
      break;
    }
    default: break;
  }
}

/* One parameter: name, unit, default, doc and whether the model must give it.  A parameter that
 * is required only in some configurations (HZE_REQUIRED_WHEN) has a doc ending in
 * "; required WHEN": the clause moves into the bracket. */
static void print_param(const hze_param* p) {
  char def[48], doc[1024];
  fmt_default(p, def, sizeof def);
  snprintf(doc, sizeof doc, "%s", p->doc ? p->doc : "");
  char tag[1024] = "";
  if (p->flags & HZE_REQUIRED) {
    snprintf(tag, sizeof tag, " [required]");
  } else if (p->flags & HZE_REQUIRED_WHEN) {
    char* when = strstr(doc, "; required ");
    if (when) {
      snprintf(tag, sizeof tag, " [%s]", when + 2);
      *when = '\0';
    } else {
      snprintf(tag, sizeof tag, " [required in some configurations]");
    }
  }
  printf("  %-18s %-10s %-10s %s%s\n", p->name, *p->unit ? p->unit : "-", def, doc, tag);
}

int hz_cmd_elements(int argc, char** argv) {
  const char* only = NULL;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
      return puts("usage: hertz elements [--plugin NAME]... [TYPE]\n\n"
                  "Lists element types and their parameters (unit, default, doc; [required] when\n"
                  "the model must give it, [required when ...] when some configurations need it),\n"
                  "or one type's.  --plugin loads a plugin from the plugin path first, as a model's\n"
                  "plugin \"NAME\" would."), 0;
    if (strcmp(argv[i], "--plugin") == 0 && i + 1 < argc) {
      hz_error err = {0};
      if (hz_load_plugin(argv[++i], &err)) return hz_cli_fail(&err);
    } else if (argv[i][0] != '-' && !only) {
      only = argv[i];
    } else {
      return hz_cli_usage_error("elements", "unknown argument '%s'", argv[i]);
    }
  }
  if (only && !hz_find_type(only)) {
    fprintf(stderr, "hertz: error: no element type '%s' (hertz elements lists them)\n", only);
    return 1;
  }
  for (int t = 0; t < hz_type_count(); t++) {
    const hze_type* ty = hz_type_at(t);
    if (only && strcmp(only, ty->name) != 0) continue;
    printf("%s — %s\n", ty->name, ty->doc);
    printf("  %-18s %-10s %-10s %s\n", "parameter", "unit", "default", "what");
    for (int k = 0; k < ty->nparam; k++) print_param(&ty->params[k]);
  }
  return 0;
}
