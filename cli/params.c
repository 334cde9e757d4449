/*
 * params.c — `hertz params MODEL.lua`: the model's declared parameters.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char* PARAMS_HELP =
    "usage: hertz params MODEL.lua [--set NAME=VALUE]...\n"
    "\n"
    "Lists the model's declared parameters: name, value, default, unit, and what it is.\n"
    "Any of them can be changed with --set NAME=VALUE on run, check and params.\n";

int hz_cmd_params(int argc, char** argv) {
  hz_cli_model cm;
  memset(&cm, 0, sizeof cm);
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
      return fputs(PARAMS_HELP, stdout), 0;
    int r = hz_cli_model_flag(&cm, "params", argc, argv, &i);
    if (r < 0) return 1;
    if (!r) return hz_cli_usage_error("params", "unknown argument '%s'", argv[i]);
  }
  hz_error err = {0};
  int rc = hz_cli_load(&cm, "params", &err);
  if (rc) return hz_cli_unload(&cm), rc;
  const hz_model* m = cm.model;
  printf("%-20s %-14s %-14s %-10s %s\n", "name", "value", "default", "unit", "description");
  for (int i = 0; i < m->nparam; i++) {
    const hz_model_param* p = &m->param[i];
    /* the whole doc, however long (a preset list names every preset's source) */
    printf("%-20s %-14s %-14s %-10s %s%s%s%s\n", p->name, p->value, p->fallback,
           *p->unit ? p->unit : "-", p->doc, p->choices ? " (" : "", p->choices ? p->choices : "",
           p->choices ? ")" : "");
  }
  hz_cli_unload(&cm);
  return 0;
}
