/*
 * test_two_stage.c — models/two_stage.lua against statics and kinematics (physics.md 2.6): both
 * mesh forces T/Rb with the input turning either way (the stage-2 pinion turns clockwise: the
 * mesh must find its loaded flank), the exact output speed ratio, and a layout turned by an angle:
 * mesh forces unchanged, bearing reactions turned by that angle.  Also the "carried no load"
 * check: a one-sided mesh whose driver turns clockwise reports itself.
 */
#include "internal.h"
#include "test_util.h"

typedef struct stats {
  double f1, f2, w, fx[6], fy[6];
} stats;

static stats run(const char* speed, const char* layout) {
  hz_override sets[2] = {{"speed_rpm", speed}, {"layout_deg", layout}};
  hz_model* m = hzt_model("models/two_stage.lua", sets, 2);
  hz_options o;
  hz_options_default(&o, m);
  o.t_end = 0.08;
  o.settle = 0.06;
  hzt_series s = hzt_run(m, &o);
  stats r = {0};
  int c1 = hzt_channel(m, "mesh1_force"), c2 = hzt_channel(m, "mesh2_force"),
      cw = hzt_channel(m, "output_speed");
  for (long i = 0; i < s.n; i++) {
    r.f1 += hzt_at(&s, i, c1) / s.n;
    r.f2 += hzt_at(&s, i, c2) / s.n;
    r.w += hzt_at(&s, i, cw) / s.n;
    for (int j = 0; j < 6; j++) {
      char nx[32], ny[32];
      snprintf(nx, sizeof nx, "bearing%d_fx", j + 1);
      snprintf(ny, sizeof ny, "bearing%d_fy", j + 1);
      r.fx[j] += hzt_at(&s, i, hzt_channel(m, nx)) / s.n;
      r.fy[j] += hzt_at(&s, i, hzt_channel(m, ny)) / s.n;
    }
  }
  hzt_series_free(&s);
  hz_model_free(m);
  return r;
}

int main(void) {
  const double a0 = 20 * M_PI / 180, T = 40;
  const double rb1 = 0.5 * 1.5e-3 * 25 * cos(a0), rb3 = 0.5 * 2e-3 * 27 * cos(a0);
  const double F1 = T * 27.0 / 71 * 25.0 / 84 / rb1, F2 = T * 27.0 / 71 / rb3;
  const double ratio = 25.0 / 84 * 27.0 / 71;
  stats fwd = run("1500", "0"), rev = run("-1500", "0"), turned = run("1500", "37");
  const stats* both[2] = {&fwd, &rev};
  for (int k = 0; k < 2; k++) {
    const char* way = k ? "input clockwise" : "input counter-clockwise";
    double w_in = (k ? -1500 : 1500) * M_PI / 30;
    CHECK(fabs(both[k]->f1 / F1 - 1) < 0.01, "%s: mesh 1 force %.2f N, T/Rb = %.2f N", way,
          both[k]->f1, F1);
    CHECK(fabs(both[k]->f2 / F2 - 1) < 0.01, "%s: mesh 2 force %.2f N, T/Rb = %.2f N", way,
          both[k]->f2, F2);
    CHECK(fabs(both[k]->w / (w_in * ratio) - 1) < 1e-5, "%s: output speed %.7f rad/s, want %.7f",
          way, both[k]->w, w_in * ratio);
    printf("  --  %s: mesh forces %.2f / %.2f N (T/Rb %.2f / %.2f), speed ratio error %.1e\n", way,
           both[k]->f1, both[k]->f2, F1, F2, both[k]->w / (w_in * ratio) - 1);
  }
  /* turned layout: forces unchanged, reactions turned by 37 deg */
  double g = 37 * M_PI / 180, worst = 0, scale = 0;
  CHECK(fabs(turned.f1 / fwd.f1 - 1) < 1e-4 && fabs(turned.f2 / fwd.f2 - 1) < 1e-4,
        "layout turned by 37 deg: mesh forces %.4f / %.4f N, were %.4f / %.4f", turned.f1,
        turned.f2, fwd.f1, fwd.f2);
  for (int j = 0; j < 6; j++) {
    double rx = cos(g) * fwd.fx[j] - sin(g) * fwd.fy[j],
           ry = sin(g) * fwd.fx[j] + cos(g) * fwd.fy[j];
    worst = fmax(worst, hypot(turned.fx[j] - rx, turned.fy[j] - ry));
    scale = fmax(scale, hypot(fwd.fx[j], fwd.fy[j]));
  }
  CHECK(worst < 1e-3 * scale,
        "layout turned by 37 deg: bearing reactions off the turned ones by %.3g N (of %.1f N)",
        worst, scale);
  printf(
      "  --  layout turned by 37 deg: mesh forces change by %.1e, bearing reactions differ from "
      "the turned "
      "ones by %.2g N (largest %.1f N)\n",
      turned.f1 / fwd.f1 - 1, worst, scale);

  /* a one-sided mesh driven clockwise never touches: the after-run check names it; the cw faces,
   * auto and the element's default (auto) carry the load */
  const char* flanks[4] = {"ccw", "cw", "auto", "default"};
  for (int k = 0; k < 4; k++) {
    hz_override f[1] = {{"flank", flanks[k]}};
    hz_model* m = hzt_model("tests/models/cw_pair.lua", f, 1);
    hz_error err = {0};
    hz_data* d = hz_data_new(m, &err);
    hz_options o;
    hz_options_default(&o, m);
    CHECK(hz_run(m, d, &o, NULL, NULL, &err) == 0, "cw pair: %s", err.msg);
    /* the element's after-run hook, as the public API reports it */
    const hz_warning* w = hz_data_warning(d, HZ_WARN_ELEMENT_RUN);
    long n = w->count;
    const char* got = n ? w->msg : "";
    if (k == 0) {
      CHECK(
          n == 1 &&
              strstr(
                  got,
                  "cw_pair.lua:13: element 'cw_mesh' (gear_mesh): carried no load during the run: "
                  "does the driver turn the other way?"),
          "clockwise driver on the ccw faces: want the warning, got %ld: \"%s\"", n, got);
      printf("  --  %s\n", got);
    } else {
      CHECK(n == 0, "clockwise driver, loaded_flank = %s: %ld warnings (%s)", flanks[k], n, got);
    }
    hz_data_free(d);
    hz_model_free(m);
  }
  return hzt_finish();
}
