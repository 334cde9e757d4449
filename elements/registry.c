/*
 * registry.c — the one table of built-in element types.  A new built-in is one file in
 * elements/ and one line here.
 */
#include <string.h>

#include "../engine/internal.h"

extern const hze_type hze_body_type;
extern const hze_type hze_spring_type;
extern const hze_type hze_shaft_type;
extern const hze_type hze_force_type;
extern const hze_type hze_motor_type;
extern const hze_type hze_prescribed_speed_type;
extern const hze_type hze_ball_bearing_type;
extern const hze_type hze_gear_mesh_type;

const hze_type* const hz_builtin_types[] = {
    &hze_body_type,  &hze_spring_type, &hze_shaft_type,
    &hze_force_type, &hze_motor_type,  &hze_prescribed_speed_type,
    &hze_ball_bearing_type, &hze_gear_mesh_type,
};
const int hz_builtin_count = (int)(sizeof hz_builtin_types / sizeof *hz_builtin_types);

int hz_type_count(void) { return hz_builtin_count; }

const hze_type* hz_type_at(int i) {
  return (i >= 0 && i < hz_builtin_count) ? hz_builtin_types[i] : NULL;
}

const hze_type* hz_find_type(const char* name) {
  for (int i = 0; i < hz_type_count(); i++)
    if (strcmp(hz_type_at(i)->name, name) == 0) return hz_type_at(i);
  return NULL;
}
