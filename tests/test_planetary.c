/*
 * test_planetary.c — models/planetary.lua (physics.md 13.3): the carrier/sun speed ratio
 * Zs/(Zs + Zr), torque balance and equal load sharing, energy conservation with damping off, the
 * McFadden-Smith structure at a fixed sensor (every line near the mesh frequency at a multiple of
 * N fc), a sun spall lifting the envelope line at the sun's local-fault frequency N (fs - fc), and
 * a planet-bearing defect showing at its frequency taken relative to the carrier. Spectra need rtol
 * 1e-8: the planets' fixed-frame displacements are of the carrier radius.
 */
#include "hertz_analysis.h"
#include "test_util.h"

static const double ZS = 25, ZR = 95, N = 3;

static hzt_series run(const hz_model* m, double t_end, double settle, double rtol) {
  hz_options o;
  hz_options_default(&o, m);
  o.t_end = t_end;
  o.settle = settle;
  o.rtol = rtol;
  return hzt_run(m, &o);
}

static double* column(const hzt_series* s, int c) {
  double* x = malloc((size_t)s->n * sizeof *x);
  for (long i = 0; i < s->n; i++) x[i] = hzt_at(s, i, c);
  return x;
}

static double mean(const hzt_series* s, int c) {
  double m = 0;
  for (long i = 0; i < s->n; i++) m += hzt_at(s, i, c) / s->n;
  return m;
}

/* The planetary frequencies come from what each mesh publishes (hze_type.mesh), never from an
 * element's name: the gear meshes under another type name give the same sets, numbers and all;
 * without the hook there is no set. */
static void sets_by_hook(void) {
  hz_model* m = hzt_model("models/planetary.lua", NULL, 0);
  hz_planetary_set ref[2], got[2];
  int n = hz_planetary_sets(m, ref, 2);
  CHECK(n == 1 && ref[0].planets == 3 && fabs(ref[0].mesh_hz - 494.792) < 1e-3,
        "planetary.lua: %d sets, %d planets, mesh %.3f Hz; want 1, 3, 494.792", n,
        n ? ref[0].planets : 0, n ? ref[0].mesh_hz : 0.0);
  const hze_type* gear = hz_find_type("gear_mesh");
  hze_type renamed = *gear, hookless = *gear;
  renamed.name = "some_mesh";
  hookless.mesh = NULL;
  const hze_type* saved[64];
  CHECK(m->nelem <= 64, "planetary.lua: %d elements, the test keeps 64", m->nelem);
  for (int pass = 0; pass < 2 && m->nelem <= 64; pass++) {
    for (int e = 0; e < m->nelem; e++) {
      saved[e] = m->elem_type[e];
      if (m->elem_type[e] == gear) m->elem_type[e] = pass ? &hookless : &renamed;
    }
    int k = hz_planetary_sets(m, got, 2);
    if (pass == 0)
      CHECK(k == 1 && strcmp(got[0].carrier, ref[0].carrier) == 0 &&
                got[0].planets == ref[0].planets && got[0].mesh_hz == ref[0].mesh_hz &&
                got[0].sun_hz == ref[0].sun_hz && got[0].ring_hz == ref[0].ring_hz &&
                got[0].planet_hz == ref[0].planet_hz && got[0].carrier_hz == ref[0].carrier_hz,
            "meshes renamed 'some_mesh': %d sets (mesh %.3f Hz), want the same as gear_mesh's", k,
            k ? got[0].mesh_hz : 0.0);
    else
      CHECK(k == 0, "meshes without the mesh hook: %d planetary sets, want 0", k);
    for (int e = 0; e < m->nelem; e++) m->elem_type[e] = saved[e];
  }
  hz_model_free(m);
}

int main(void) {
  sets_by_hook();
  const double fs_sun = 25.0, fc = fs_sun * ZS / (ZS + ZR), fm = ZR * fc, fsf = N * (fs_sun - fc);
  const double T_c = 100, T_s = T_c * ZS / (ZS + ZR),
               rbs = 0.5 * 1.5e-3 * ZS * cos(20 * M_PI / 180);
  /* healthy: kinematics, statics, McFadden-Smith */
  hz_model* m = hzt_model("models/planetary.lua", NULL, 0);
  hzt_series s = run(m, 0.384, 0.05, 1e-8); /* 2 fc per bin: Hann leaves neighbouring lines clean */
  double ws = mean(&s, hzt_channel(m, "sun_speed")), wc = mean(&s, hzt_channel(m, "carrier_speed"));
  CHECK(fabs(wc / ws / (ZS / (ZS + ZR)) - 1) < 1e-6,
        "carrier/sun speed ratio %.9f, Zs/(Zs+Zr) = %.9f", wc / ws, ZS / (ZS + ZR));
  double Tr = mean(&s, hzt_channel(m, "ring_torque"));
  /* ring_torque is the support's torque k theta_r: the ring receives its opposite */
  CHECK(fabs((T_s - Tr - T_c) / T_c) < 2e-3,
        "torque balance: sun %.3f + ring %.3f - carrier %.3f = %.3g N*m", T_s, -Tr, T_c,
        T_s - Tr - T_c);
  double worst = 0;
  for (int n = 1; n <= N; n++) {
    char nm[32];
    snprintf(nm, sizeof nm, "sun_planet%d_force", n);
    worst = fmax(worst, fabs(mean(&s, hzt_channel(m, nm)) / (T_s / (N * rbs)) - 1));
    snprintf(nm, sizeof nm, "ring_planet%d_force", n);
    worst = fmax(worst, fabs(mean(&s, hzt_channel(m, nm)) / (T_s / (N * rbs)) - 1));
  }
  CHECK(worst < 0.005, "load sharing: every mesh carries T_sun / (N Rb_sun) within %.2g", worst);
  printf(
      "  --  carrier/sun %.9f (Zs/(Zs+Zr) %.9f); ring reaction %.3f N*m (sun %.3f, carrier %.1f); "
      "mesh loads "
      "within %.1e of T/(N Rb)\n",
      wc / ws, ZS / (ZS + ZR), -Tr, T_s, T_c, worst);
  double* x = column(&s, hzt_channel(m, "sensor"));
  hz_spectrum sp;
  hz_amplitude_spectrum(x, s.n, 25600, &sp);
  double on = 0, off = 0;
  int best = 0;
  for (int k = (int)(ZR - 5); k <= ZR + 5; k++) {
    double a = hz_spectrum_peak(&sp, k * fc, 0, NULL);
    if (k % (int)N == 0 && a > on) on = a, best = k;
    if (k % (int)N != 0) off = fmax(off, a);
  }
  CHECK(on > 100 * off,
        "fixed sensor near the mesh frequency %.1f Hz: the largest line at a multiple of N fc (%d "
        "fc) "
        "%.3g, off-multiple lines up to %.3g",
        fm, best, on, off);
  printf(
      "  --  fixed sensor: lines at multiples of N fc (%d fc = %.1f Hz: %.3g m/s^2), other lines "
      "within "
      "mesh +-5 fc at most %.2g\n",
      best, best * fc, on, off);
  hz_spectrum_free(&sp);
  /* a tooth fault modulates the mesh vibration: the envelope of the band around the mesh
   * frequency and its first harmonics */
  hz_envelope_spectrum(x, s.n, 25600, 300, 1500, &sp);
  double healthy = hz_spectrum_peak(&sp, fsf, 1, NULL);
  hz_spectrum_free(&sp);
  /* planet bearing (9 balls, 6.35 / 31 mm): an inner-race (pin) defect at BPFI from the planet's
   * speed relative to the carrier, fp - fc; not from its absolute speed */
  const double gam = 6.35 / 31, fp = fc - (fs_sun - fc) * ZS / 35;
  const double bpfi_rel = 4.5 * (1 + gam) * fabs(fp - fc), bpfi_abs = 4.5 * (1 + gam) * fabs(fp);
  hz_envelope_spectrum(x, s.n, 25600, 2000, 12000, &sp);
  double healthy_b = hz_spectrum_peak(&sp, bpfi_rel, 1, NULL);
  hz_spectrum_free(&sp);
  free(x);
  hzt_series_free(&s);
  hz_model_free(m);

  /* sun spall: the envelope line at N (fs - fc) */
  hz_override spall[1] = {{"fault", "sun_spall"}};
  m = hzt_model("models/planetary.lua", spall, 1);
  s = run(m, 0.192, 0.05, 1e-8);
  x = column(&s, hzt_channel(m, "sensor"));
  hz_envelope_spectrum(x, s.n, 25600, 300, 1500, &sp);
  double spalled = hz_spectrum_peak(&sp, fsf, 1, NULL);
  CHECK(spalled >= 10 * healthy,
        "sun spall: envelope at the sun fault frequency %.3f Hz %.3g, healthy %.3g", fsf, spalled,
        healthy);
  printf("  --  sun spall: envelope at N (fs - fc) = %.3f Hz %.3g vs healthy %.3g (%.0fx)\n", fsf,
         spalled, healthy, spalled / healthy);
  hz_spectrum_free(&sp);
  free(x);
  hzt_series_free(&s);
  hz_model_free(m);

  /* planet bearing inner-race defect */
  hz_override pb[1] = {{"fault", "planet_bearing_inner"}};
  m = hzt_model("models/planetary.lua", pb, 1);
  s = run(m, 0.192, 0.05, 1e-8);
  x = column(&s, hzt_channel(m, "sensor"));
  hz_envelope_spectrum(x, s.n, 25600, 2000, 12000, &sp);
  double rel = hz_spectrum_peak(&sp, bpfi_rel, 1, NULL),
         absl = hz_spectrum_peak(&sp, bpfi_abs, 1, NULL);
  CHECK(rel >= 10 * healthy_b && rel >= 10 * absl,
        "planet bearing inner defect: envelope at BPFI relative to the "
        "carrier (%.2f Hz) %.3g, healthy %.3g, at the absolute-speed BPFI (%.2f Hz) %.3g",
        bpfi_rel, rel, healthy_b, bpfi_abs, absl);
  printf(
      "  --  planet bearing, inner race: envelope at BPFI(fp - fc) = %.2f Hz %.3g vs healthy %.3g "
      "(%.0fx); at "
      "BPFI(fp) = %.2f Hz only %.3g\n",
      bpfi_rel, rel, healthy_b, rel / healthy_b, bpfi_abs, absl);
  hz_spectrum_free(&sp);
  free(x);
  hzt_series_free(&s);
  hz_model_free(m);

  /* damping off, frozen stiffness, free running: energy */
  hz_override cons[2] = {{"damping", "false"}, {"mesh_stiffness", "mean"}};
  m = hzt_model("models/planetary.lua", cons, 2);
  s = run(m, 0.02, 0, 1e-10);
  int ce = hzt_channel(m, "energy");
  double e0 = hzt_at(&s, 0, ce), drift = 0;
  for (long i = 0; i < s.n; i++) drift = fmax(drift, fabs(hzt_at(&s, i, ce) - e0));
  CHECK(drift <= 1e-6 * e0, "undamped planetary: energy drift %.3g of %.4g J", drift / e0, e0);
  printf("  --  undamped, frozen stiffness: energy drift %.2g of %.4g J over 0.02 s\n", drift / e0,
         e0);
  hzt_series_free(&s);
  hz_model_free(m);
  return hzt_finish();
}
