/*
 * linear_cli.h — what `hertz static`, `modes`, `campbell` and `frf` share: the operating-point
 * flags and JSON strings.
 */
#ifndef HZ_LINEAR_CLI_H
#define HZ_LINEAR_CLI_H

#include <stdio.h>

#include "cli.h"
#include "gnuplot.h" /* hz_cli_gnuplot */
#include "hertz_linear.h"

/* |--mesh-angle| at most this, degrees (Python's mesh_angle_deg too) */
#define HZ_CLI_MAX_ANGLE_DEG 3.6e8
/* --mesh-angle DEG, --samples N.  Returns 1 if consumed, 0 if not ours, -1 on error. */
int hz_cli_point_flag(const char* cmd, int argc, char** argv, int* i, hz_point_options* o);
/* Index of the DOF called name, or -1 with a message on stderr. */
int hz_cli_dof(const hz_model* m, const char* cmd, const char* name);
/* The operating point the analyses start from: `at` < 0 the static equilibrium (o as given),
 * else the state a run reaches at time `at` (o switched to frozen at that state).  y: nstate. */
int hz_cli_operating_point(hz_cli_model* cm, double at, hz_point_options* o, double* y,
                           hz_static_report* rep, hz_error* err);
void hz_cli_json_string(FILE* f, const char* s);
/* "png" or "svg" from a figure name, or NULL with a message. */
const char* hz_cli_figure_kind(const char* cmd, const char* out);

#endif
