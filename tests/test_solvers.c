/*
 * test_solvers.c — the integrator table: one parser for the names users type, the flags that
 * decide which models an integrator takes, and the run's checks of the options against them.
 */
#include "internal.h"
#include "test_util.h"

int main(void) {
  CHECK(hz_solver_count() == 3, "%d integrators", hz_solver_count());
  CHECK(strcmp(hz_solver_names(), "cvode, ida or erk") == 0, "names: %s", hz_solver_names());
  CHECK(strcmp(hz_linsol_names(), "klu, dense, klu-full or lapack") == 0, "linsol names: %s",
        hz_linsol_names());
  for (int i = 0; i < hz_solver_count(); i++) {
    hz_solver s = (hz_solver)-1;
    CHECK(hz_solver_from_name(hz_solver_name((hz_solver)i), &s) == 0 && (int)s == i,
          "round trip of %s", hz_solver_name((hz_solver)i));
  }
  hz_solver s = HZ_IDA;
  CHECK(hz_solver_from_name("rk4", &s) == -1 && s == HZ_IDA, "an unknown name leaves *out alone");
  CHECK(hz_solver_from_name(NULL, &s) == -1, "NULL is no name");
  CHECK(hz_solver_from_name("erk", &s) == 0 && s == HZ_ERK, "erk parses");
  CHECK(hz_solver_name((hz_solver)3) == NULL && hz_solver_flags((hz_solver)-1) == 0,
        "outside the table: no name, no flags");
  hz_linsol l = HZ_DENSE;
  CHECK(hz_linsol_from_name("klu-full", &l) == 0 && l == HZ_KLU_FULL, "klu-full parses");
  CHECK(hz_linsol_from_name("lu", &l) == -1 && hz_linsol_name((hz_linsol)7) == NULL,
        "unknown linear solver");
  CHECK((hz_solver_flags(HZ_IDA) & HZ_SOLVER_CONSTRAINTS) &&
            !(hz_solver_flags(HZ_CVODE) & HZ_SOLVER_CONSTRAINTS) &&
            !(hz_solver_flags(HZ_ERK) & (HZ_SOLVER_LINSOL | HZ_SOLVER_IMPLICIT)) &&
            (hz_solver_flags(HZ_CVODE) & HZ_SOLVER_LINSOL),
        "flags: cvode %u, ida %u, erk %u", hz_solver_flags(HZ_CVODE), hz_solver_flags(HZ_IDA),
        hz_solver_flags(HZ_ERK));

  /* the run checks options against the table */
  hz_model* m = hzt_model("tests/models/drive_ida.lua", NULL, 0);
  hz_error err = {0};
  hz_data* d = hz_data_new(m, &err);
  hz_options o;
  hz_options_default(&o, m);
  o.solver = HZ_ERK;
  CHECK(hz_run(m, d, &o, NULL, NULL, &err) == HZ_ERR_INPUT && strstr(err.msg, "use solver ida"),
        "erk on a constrained model: %s", err.msg);
  err = (hz_error){0}; /* an hz_error keeps its first message */
  o.solver = (hz_solver)9;
  CHECK(hz_run(m, d, &o, NULL, NULL, &err) == HZ_ERR_INPUT &&
            strstr(err.msg, "no integrator 9 (there are: cvode, ida or erk)"),
        "an index outside the table: %s", err.msg);
  err = (hz_error){0};
  o.solver = HZ_IDA, o.linsol = (hz_linsol)5;
  CHECK(hz_run(m, d, &o, NULL, NULL, &err) == HZ_ERR_INPUT &&
            strstr(err.msg, "no linear solver 5 (there are: klu, dense, klu-full or lapack)"),
        "a linear solver outside the list: %s", err.msg);
  err = (hz_error){0};
  o.linsol = HZ_KLU, o.t_end = 0.01;
  CHECK(hz_run(m, d, &o, NULL, NULL, &err) == 0 && hz_data_stats(d)->steps > 0, "ida runs it: %s",
        err.msg);
  hz_data_free(d);
  hz_model_free(m);
  return hzt_finish();
}
