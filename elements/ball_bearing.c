/*
 * ball_bearing.c — deep-groove ball bearing with radial clearance, Hertzian ball contacts and
 * localized defects (physics.md 3).
 *
 * Between an inner-race body and an outer-race body (x, y each; the outer may be ground).  Ball i
 * sits at phi_i = (omega_c/omega_s) theta_s + phi0 + 2 pi i / Nb, with theta_s the rotation of
 * the shaft that carries the inner race, read from the state (physics.md 3.2), so run-up, speed
 * fluctuation and the gear's opposite sense of rotation need nothing special.  Its deflection is
 *     delta_i = (xs - xh) cos phi_i + (ys - yh) sin phi_i - c/2 - Delta_i        (3.3)
 * and it pushes with Q_i = K delta_i^1.5 + C d(delta_i)/dt while delta_i > 0, clipped at Q_i >= 0.
 * (fx, fy) = sum Q_i (cos phi_i, sin phi_i) acts on the outer race, the opposite on the inner.
 *
 * K comes from the geometry (Harris: ellipticity from the curvature difference via complete
 * elliptic integrals; or Hamrock-Brewe closed forms), inner and outer contacts in series (3.1);
 * or it is given.  C is a linearised contact damping, C = 2 zeta sqrt(m_ball k_lin) with
 * k_lin = 1.5 K sqrt(delta0) — the reference paper's C = 2 zeta m K has no consistent units (3.3).
 *
 * Defects (3.4): a pit of width Wd and depth H on the outer race (fixed at its angle), the inner
 * race (at its angle + theta_s), or one ball (meets the outer race when its spin angle points
 * outward and the inner race half a turn later: 2 x BSF).  While a ball is over the pit its
 * deflection drops by Delta = min(H, rb - sqrt(rb^2 - (Wd/2)^2)), optionally corrected for the
 * race curvature (the chord's sagitta: about -18 % on the outer race, +28 % on the inner, for a
 * 6304).  Profiles: `rect`, the reference paper's step; `halfsine`, Delta cos(pi s / 2h) across the pit,
 * continuous and kinder to an implicit integrator.
 *
 * Slip (physics.md 12.1): with `slip` > 0 the cage angle is omega_c/omega_s (theta_s + psi(theta_s))
 * with psi a seeded band-limited random walk (slip_process.h), so the cage speed fluctuates by
 * `slip` RMS; each ball also wanders in its pocket by `ball_jitter` RMS, and a ball's spin follows
 * the cage's.  Both are smooth tables built here, so the RHS stays deterministic and C1.
 *
 * What a measured bearing adds (physics.md 15; all off by default): the inner raceway's
 * `eccentricity` on its shaft, turning with it (the races press together once per revolution:
 * the fr family of an outer-race fault comes from the contact law); the `edge` pit profile, a
 * gradual entry and a re-stressing at the exit edge (Sawalhi & Randall 2011); and the random
 * waviness of the raceways and of each ball (`waviness_outer`, `waviness_inner`,
 * `waviness_ball`, orders 2 to `waviness_orders` with 1/order amplitudes), the distributed
 * excitation that makes a healthy bearing sound like one.  Each adds to the ball's deflection.
 */
#include <math.h>
#include <stdlib.h>

#include "hertz_element.h"
#include "rolling_bearing.h"
#include "slip_process.h"
#include "waviness.h"

/* a defect record: the fields both bearings have (HZB_PIT_*), then this one's */
enum {
  D_BALL = HZB_PIT_WHICH,
  D_NFIELD
};

static const hze_param defect_fields[D_NFIELD] = {
    [HZB_PIT_RACE] = {"race", HZE_ENUM, "", 0, 0, 0, HZE_REQUIRED, "outer|inner|ball", "where the pit is", NULL, 0},
    [HZB_PIT_WIDTH] = {"width", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
                 "circumferential width Wd", NULL, 0},
    [HZB_PIT_DEPTH] = {"depth", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
                 "depth H", NULL, 0},
    [HZB_PIT_ANGLE] = {"angle", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "centre: outer race, fixed; inner race, at t = 0 (turns with the shaft); ball, spin phase", NULL, 0},
    [HZB_PIT_PROFILE] = {"profile", HZE_ENUM, "", 0, 0, 0, 0, "rect|halfsine|step|edge",
                   "drop across the pit: the reference paper's step with C1 edges 0.1 % of the pit "
                   "wide, half-sine, the exact step, or edge (a gradual entry, re-stressed at the "
                   "exit edge)", NULL, 0},
    [D_BALL] = {"ball", HZE_INT, "", 1, 1, 1000, 0, NULL, "which ball (ball defects), 1-based", NULL, 0},
};

enum {
  P_INNER, P_OUTER, P_SHAFT, P_SPEED, P_NB, P_DB, P_DM, P_ALPHA, P_FI, P_FO, P_CLEARANCE,
  P_METHOD, P_K, P_E, P_NU, P_RHO, P_ZETA, P_DELTA0, P_C, P_CLIP, P_PHASE, P_DEFECTS, P_CURVATURE,
  P_SLIP, P_SLIP_REVS, P_JITTER, P_SEED, P_OUTER_SHAFT, P_ECC, P_ECC_PHASE,
  P_WAVY_O, P_WAVY_I, P_WAVY_B, P_WAVY_L,
  NPARAM
};

static const hze_param params[NPARAM] = {
    [P_INNER] = {"inner", HZE_BODY, "", 0, 0, 0, HZE_REQUIRED, NULL, "inner-race body (x, y)", NULL, 0},
    [P_OUTER] = {"outer", HZE_BODY, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                 "outer-race body (x, y), or ground", NULL, 0},
    [P_SHAFT] = {"shaft", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                 "rotation carrying the inner race; omitted: the shaft turns at `speed`", NULL, 0},
    [P_SPEED] = {"speed", HZE_REAL, "rad/s", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "shaft speed when no `shaft` DOF is given", NULL, 0},
    [P_NB] = {"n_balls", HZE_INT, "", 0, 1, 200, HZE_REQUIRED, NULL, "number of balls Nb", NULL, 0},
    [P_DB] = {"ball_diameter", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE,
              NULL, "ball diameter db", NULL, 0},
    [P_DM] = {"pitch_diameter", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE,
              NULL, "pitch diameter dm", NULL, 0},
    [P_ALPHA] = {"contact_angle", HZE_REAL, "rad", 0, 0, 1.5, 0, NULL, "contact angle (0: deep groove)", NULL, 0},
    [P_FI] = {"fi", HZE_REAL, "", 0.52, 0.5, 1.0, HZE_MIN_EXCLUSIVE, NULL,
              "inner groove curvature factor (groove radius / db)", NULL, 0},
    [P_FO] = {"fo", HZE_REAL, "", 0.52, 0.5, 1.0, HZE_MIN_EXCLUSIVE, NULL,
              "outer groove curvature factor", NULL, 0},
    [P_CLEARANCE] = {"clearance", HZE_REAL, "m", 0, 0, 1e-3, 0, NULL, "diametral clearance c", NULL, 0},
    [P_METHOD] = {"stiffness", HZE_ENUM, "", 0, 0, 0, 0, "harris|hamrock_brewe|given",
                  "how K is found", NULL, 0},
    [P_K] = {"k_contact", HZE_REAL, "N/m^1.5", 0, 0, HUGE_VAL,
             HZE_MIN_EXCLUSIVE | HZE_REQUIRED_WHEN, NULL,
             "combined ball stiffness K; required when stiffness = \"given\"", NULL, 0},
    [P_E] = {"E", HZE_REAL, "Pa", 206e9, 0, HUGE_VAL, HZE_MIN_EXCLUSIVE, NULL, "Young's modulus", NULL, 0},
    [P_NU] = {"nu", HZE_REAL, "", 0.3, 0, 0.5, HZE_MAX_EXCLUSIVE, NULL, "Poisson's ratio", NULL, 0},
    [P_RHO] = {"density", HZE_REAL, "kg/m^3", 7850, 0, HUGE_VAL, HZE_MIN_EXCLUSIVE, NULL,
               "ball density (ball mass for the damping)", NULL, 0},
    [P_ZETA] = {"zeta", HZE_REAL, "", 0.05, 0, 10, 0, NULL, "contact damping ratio at delta0", NULL, 0},
    [P_DELTA0] = {"delta0", HZE_REAL, "m", 5e-6, 0, 1e-3, HZE_MIN_EXCLUSIVE, NULL,
                  "reference deflection for the linearised damping", NULL, 0},
    [P_C] = {"c_contact", HZE_REAL, "N*s/m", 0, 0, HUGE_VAL, 0, NULL,
             "contact damping per ball, overrides zeta when given", NULL, 0},
    [P_CLIP] = {"clip", HZE_BOOL, "", 1, 0, 1, 0, NULL,
                "clip Q >= 0: a contact pushes, never pulls", NULL, 0},
    [P_PHASE] = {"cage_phase", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "angle of ball 1 at theta_s = 0", NULL, 0},
    [P_DEFECTS] = {"defects", HZE_RECORDS, "", 0, 0, 0, 0, NULL,
                   "localized defects: {race=, width=, depth=, angle=, profile=, ball=}",
                   defect_fields, D_NFIELD},
    [P_CURVATURE] = {"race_curvature", HZE_BOOL, "", 0, 0, 1, 0, NULL,
                     "correct the drop for the race's curvature (outer smaller, inner larger)", NULL, 0},
    [P_SLIP] = {"slip", HZE_REAL, "", 0, 0, 0.2, 0, NULL,
                "RMS random fluctuation of the cage speed, as a fraction (0.01-0.02 is typical)", NULL, 0},
    [P_SLIP_REVS] = {"slip_revs", HZE_REAL, "", 10, 0.5, 1e4, 0, NULL,
                     "correlation length of the slip in shaft revolutions (its band: 1/slip_revs orders)", NULL, 0},
    [P_JITTER] = {"ball_jitter", HZE_REAL, "rad", 0, 0, 0.5, 0, NULL,
                  "RMS wander of each ball in its pocket; not given: slip * 2 pi / n_balls", NULL, 0},
    [P_SEED] = {"seed", HZE_INT, "", 1, 0, 2147483647, 0, NULL,
                "seed of the slip and jitter (mixed with the element's name)", NULL, 0},
    [P_OUTER_SHAFT] = {"outer_shaft", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                       "rotation carrying the outer race (a planet bearing: the planet's theta); "
                       "omitted: the outer race does not turn", NULL, 0},
    [P_ECC] = {"eccentricity", HZE_REAL, "m", 0, 0, 1e-3, 0, NULL,
               "eccentricity of the inner raceway on the shaft, turning with it (the radial runout "
               "reads twice it; ISO 492 normal class: runout 10-15 um for 18-50 mm bores)", NULL, 0},
    [P_ECC_PHASE] = {"eccentricity_phase", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                     "direction of the eccentricity at theta_s = 0", NULL, 0},
    [P_WAVY_O] = {"waviness_outer", HZE_REAL, "m", 0, 0, 1e-4, 0, NULL,
                  "RMS waviness and roughness of the outer raceway (0.05-1 um; physics.md 15.4)", NULL, 0},
    [P_WAVY_I] = {"waviness_inner", HZE_REAL, "m", 0, 0, 1e-4, 0, NULL,
                  "RMS waviness and roughness of the inner raceway", NULL, 0},
    [P_WAVY_B] = {"waviness_ball", HZE_REAL, "m", 0, 0, 1e-4, 0, NULL,
                  "RMS waviness and roughness of each ball (each its own)", NULL, 0},
    [P_WAVY_L] = {"waviness_orders", HZE_INT, "", 200, 2, 2000, 0, NULL,
                  "highest waviness order (orders 2 to it, amplitude ~ 1/order): wavelengths down to "
                  "about the contact's width", NULL, 0},
};

typedef struct bearing {
  hzb_races r;
  int nb, clip;
  double db, dm, gamma, half_clear;
  double cage;   /* omega_cage / omega_shaft */
  double spin;   /* ball spin relative to the cage per shaft radian, (dm/2db)(1 - gamma^2) */
  double k, c, phase;
  double ki, ko; /* inner and outer contact stiffness (metadata) */
  int ndef;
  hzb_pit def[HZB_MAX_PITS];
  double* ci; /* (nb) cos and sin of 2 pi i / Nb: each ball is the cage angle plus a fixed */
  double* si; /* rotation, so one sincos per evaluation places all the balls */
  double slip, jitter;
  hzb_slip walk; /* the cage's phase wander, rad of shaft angle (off: walk.n == 0) */
  hzb_slip* jit; /* (nb) each ball's wander in its pocket, rad, or NULL */
  double ecc, ecc_phase; /* the inner raceway's eccentricity on the shaft (physics.md 15.1) */
  int wavy;              /* any waviness (physics.md 15.4) */
  hzb_slip wo, wi;       /* raceway waviness, functions of the angle on the race */
  hzb_slip* wb;          /* (nb) each ball's, of its spin phase, or NULL */
  double wavy_rms[3];
} bearing;

/* ---- contact stiffness (physics.md 3.1) ------------------------------------------------- */

/* complete elliptic integrals of parameter m (K(m), E(m)) by the arithmetic-geometric mean */
static void ellip(double m, double* K, double* E) {
  double a = 1.0, b = sqrt(1.0 - m), c2sum = 0.5 * m, pow2 = 0.5;
  for (int i = 0; i < 40 && fabs(a - b) > 1e-16 * a; i++) {
    double an = 0.5 * (a + b), cn = 0.5 * (a - b);
    b = sqrt(a * b);
    a = an;
    pow2 *= 2.0;
    c2sum += pow2 * cn * cn;
  }
  *K = M_PI / (2.0 * a);
  *E = *K * (1.0 - c2sum);
}

/* Harris: solve F(rho) = [(k^2+1)E - 2K] / [(k^2-1)E] for the ellipticity k, then
 * K_contact = [2 sqrt2 E / (3 (1 - nu^2))] (sum rho)^-1/2 (delta*)^-3/2 */
static double harris(double sum_rho, double f_rho, double E, double nu) {
  double lo = 1.0 + 1e-9, hi = 200.0;
  for (int it = 0; it < 200; it++) {
    double kap = 0.5 * (lo + hi), K, Ee;
    ellip(1.0 - 1.0 / (kap * kap), &K, &Ee);
    double F = ((kap * kap + 1.0) * Ee - 2.0 * K) / ((kap * kap - 1.0) * Ee);
    if (F < f_rho) lo = kap;
    else hi = kap;
  }
  double kap = 0.5 * (lo + hi), K, Ee;
  ellip(1.0 - 1.0 / (kap * kap), &K, &Ee);
  double dstar = (2.0 * K / M_PI) * cbrt(M_PI / (2.0 * kap * kap * Ee));
  return (2.0 * M_SQRT2 * E / (3.0 * (1.0 - nu * nu))) / sqrt(sum_rho) / pow(dstar, 1.5);
}

/* Hamrock & Brewe 1983 closed forms */
static double hamrock_brewe(double rx, double ry, double E, double nu) {
  double kap = 1.0339 * pow(ry / rx, 0.636);
  double ee = 1.0003 + 0.5968 * rx / ry;
  double ff = 1.5277 + 0.6023 * log(ry / rx);
  double R = 1.0 / (1.0 / rx + 1.0 / ry);
  return M_PI * kap * (E / (1.0 - nu * nu)) * sqrt(R * ee / (4.5 * ff * ff * ff));
}

/* Exposed for tests and `hertz freqs`: ki, ko and the series combination. */
double hze_ball_bearing_stiffness(double db, double dm, double alpha, double fi, double fo,
                                  double E, double nu, int method, double* ki, double* ko);
double hze_ball_bearing_stiffness(double db, double dm, double alpha, double fi, double fo,
                                  double E, double nu, int method, double* ki, double* ko) {
  double g = db * cos(alpha) / dm;
  if (method == 1) {
    double ry_i = fi * db / (2 * fi - 1), ry_o = fo * db / (2 * fo - 1);
    *ki = hamrock_brewe(db * (1 - g) / 2, ry_i, E, nu);
    *ko = hamrock_brewe(db * (1 + g) / 2, ry_o, E, nu);
  } else {
    double si = (4 - 1 / fi + 2 * g / (1 - g)) / db, so = (4 - 1 / fo - 2 * g / (1 + g)) / db;
    double Fi = (1 / fi + 2 * g / (1 - g)) / (4 - 1 / fi + 2 * g / (1 - g));
    double Fo = (1 / fo - 2 * g / (1 + g)) / (4 - 1 / fo - 2 * g / (1 + g));
    *ki = harris(si, Fi, E, nu);
    *ko = harris(so, Fo, E, nu);
  }
  return pow(pow(1 / *ki, 2.0 / 3.0) + pow(1 / *ko, 2.0 / 3.0), -1.5);
}

/* ---- declare ------------------------------------------------------------------------------ */

static int check(hze_build* b) {
  double db = hze_real(b, P_DB), dm = hze_real(b, P_DM);
  if (!(db < dm))
    return hze_fail(b, P_DB, "%g m is not smaller than the pitch diameter %g m", db, dm);
  hzb_bearing_geometry g = {hze_int(b, P_NB), db, dm, "ball"};
  if (hzb_bearing_fits(b, P_NB, &g)) return 1;
  if (hze_enum(b, P_METHOD) == 2 && !hze_is_set(b, P_K))
    return hze_fail(b, P_K, "is required when stiffness = \"given\"");
  return hzb_pits_check(b, P_DEFECTS, D_NFIELD, &g);
}

static int declare(hze_build* b, void** impl) {
  bearing* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  if (hzb_races_bind(b, &s->r, P_INNER, P_OUTER, P_SHAFT, P_OUTER_SHAFT, P_SPEED)) return 1;
  s->nb = hze_int(b, P_NB);
  s->db = hze_real(b, P_DB);
  s->dm = hze_real(b, P_DM);
  s->gamma = s->db * cos(hze_real(b, P_ALPHA)) / s->dm;
  s->half_clear = 0.5 * hze_real(b, P_CLEARANCE);
  s->cage = 0.5 * (1 - s->gamma);
  s->spin = (s->dm / (2 * s->db)) * (1 - s->gamma * s->gamma);
  s->phase = hze_real(b, P_PHASE);
  s->clip = hze_bool(b, P_CLIP);
  s->ecc = hze_real(b, P_ECC);
  s->ecc_phase = hze_real(b, P_ECC_PHASE);
  int method = hze_enum(b, P_METHOD);
  double E = hze_real(b, P_E), nu = hze_real(b, P_NU);
  if (method == 2) {
    s->k = hze_real(b, P_K);
  } else {
    s->k = hze_ball_bearing_stiffness(s->db, s->dm, hze_real(b, P_ALPHA), hze_real(b, P_FI),
                                      hze_real(b, P_FO), E, nu, method, &s->ki, &s->ko);
  }
  if (hze_is_set(b, P_C)) {
    s->c = hze_real(b, P_C);
  } else {
    double mb = hze_real(b, P_RHO) * M_PI * pow(s->db, 3) / 6.0;
    double klin = 1.5 * s->k * sqrt(hze_real(b, P_DELTA0));
    s->c = 2.0 * hze_real(b, P_ZETA) * sqrt(mb * klin);
  }
  hzb_bearing_geometry g = {s->nb, s->db, s->dm, "ball"};
  s->ndef = hzb_pits_build(b, P_DEFECTS, D_NFIELD, &g, hze_bool(b, P_CURVATURE), -1, 0.0, s->def);
  s->ci = hze_alloc(b, (size_t)s->nb, sizeof *s->ci);
  s->si = hze_alloc(b, (size_t)s->nb, sizeof *s->si);
  if (!s->ci || !s->si) return 1;
  for (int i = 0; i < s->nb; i++) {
    s->ci[i] = cos(2.0 * M_PI * i / s->nb);
    s->si[i] = sin(2.0 * M_PI * i / s->nb);
  }
  /* slip: physics.md 12.1 */
  s->slip = hze_real(b, P_SLIP);
  s->jitter = hze_is_set(b, P_JITTER) ? hze_real(b, P_JITTER) : s->slip * 2.0 * M_PI / s->nb;
  uint64_t seed = (uint64_t)hze_int(b, P_SEED);
  if (s->slip > 0 && hzb_slip_walk(&s->walk, s->slip, hze_real(b, P_SLIP_REVS),
                                   hzb_slip_seed(seed, hze_name(b), 0)))
    return hze_fail(b, -1, "out of memory");
  if (hze_account(b, 2 * (size_t)s->walk.n, sizeof(double))) return 1;
  if (s->jitter > 0) {
    s->jit = hze_alloc(b, (size_t)s->nb, sizeof *s->jit);
    if (!s->jit) return 1;
    for (int i = 0; i < s->nb; i++) { /* one wander a shaft revolution or so */
      if (hzb_slip_jitter(&s->jit[i], s->jitter, 1.0, hzb_slip_seed(seed, hze_name(b), 1 + (uint64_t)i)))
        return hze_fail(b, -1, "out of memory");
      if (hze_account(b, 2 * (size_t)s->jit[i].n, sizeof(double))) return 1;
    }
  }
  /* waviness: physics.md 15.4 */
  int lmax = hze_int(b, P_WAVY_L);
  s->wavy_rms[0] = hze_real(b, P_WAVY_O);
  s->wavy_rms[1] = hze_real(b, P_WAVY_I);
  s->wavy_rms[2] = hze_real(b, P_WAVY_B);
  if (hzb_waviness(&s->wo, s->wavy_rms[0], lmax, hzb_slip_seed(seed, hze_name(b), 1000)) ||
      hzb_waviness(&s->wi, s->wavy_rms[1], lmax, hzb_slip_seed(seed, hze_name(b), 1001)))
    return hze_fail(b, -1, "out of memory");
  if (hze_account(b, 2 * (size_t)(s->wo.n + s->wi.n), sizeof(double))) return 1;
  if (s->wavy_rms[2] > 0) {
    s->wb = hze_alloc(b, (size_t)s->nb, sizeof *s->wb);
    if (!s->wb) return 1;
    for (int i = 0; i < s->nb; i++) {
      if (hzb_waviness(&s->wb[i], s->wavy_rms[2], lmax, hzb_slip_seed(seed, hze_name(b), 1002 + (uint64_t)i)))
        return hze_fail(b, -1, "out of memory");
      if (hze_account(b, 2 * (size_t)s->wb[i].n, sizeof(double))) return 1;
    }
  }
  s->wavy = s->wo.n || s->wi.n || s->wb;
  hze_output(b, "fx", "N");
  hze_output(b, "fy", "N");
  hze_output(b, "balls_in_contact", "");
  hze_output(b, "max_ball_load", "N");
  hze_output(b, "balls_on_defect", "");
  return 0;
}

static void destroy(void* impl) {
  bearing* s = impl;
  if (!s) return;
  free(s->ci);
  free(s->si);
  hzb_slip_free(&s->walk);
  if (s->jit)
    for (int i = 0; i < s->nb; i++) hzb_slip_free(&s->jit[i]);
  free(s->jit);
  hzb_slip_free(&s->wo);
  hzb_slip_free(&s->wi);
  if (s->wb)
    for (int i = 0; i < s->nb; i++) hzb_slip_free(&s->wb[i]);
  free(s->wb);
  free(s);
}

/* ---- per-ball kinematics ------------------------------------------------------------------- */

/* what all balls share in one evaluation: shaft and outer-race angles and their difference (the
 * races' relative rotation, which the slip follows), cage angle and its cosine and sine, the
 * cage's and the balls' spin rates per shaft radian, the spin phase.  Per outer-race radian the
 * cage turns by 1 - dphi and the spin by -spin_rate: defects depend on the relative rotation
 * only, so d/d tho of a drop is minus its d/d th. */
typedef struct cage_state {
  double th, tho, rel, base, c0, s0, dphi, spin_th, spin_rate;
  double ce, se; /* direction of the inner raceway's eccentricity, th + ecc_phase */
} cage_state;

/* Total defect drop of ball i at its angle phi (phi advancing by dphi per shaft radian), and its
 * derivative with respect to the shaft angle. */
static double defect_drop(const bearing* s, int i, double phi, double dphi, const cage_state* cs,
                          double* dth) {
  double sum = 0.0;
  *dth = 0.0;
  for (int k = 0; k < s->ndef; k++) {
    double off[2], rate, h, dh;
    int noff = hzb_pit_offsets(&s->def[k], i, phi, dphi, cs->th, cs->tho, cs->spin_th,
                               cs->spin_rate, off, &rate);
    for (int j = 0; j < noff; j++)
      if (hzb_pit_depth(&s->def[k], off[j], rate, &h, &dh)) {
        sum += h;
        *dth += dh;
      }
  }
  return sum;
}

typedef struct ball {
  double c, s, delta, ddelta_dth, rate, drate_dth, q, dphi, drop;
  double ddelta_dtho, drate_dtho; /* outer race rotation */
  int loaded;
} ball;

/* the cage turns at cage * inner + (1 - cage) * outer (physics.md 13.3): by cage * rel from the
 * outer race */
static void cage_at(const bearing* s, const hze_eval* ev, cage_state* k) {
  int turns = s->r.tho >= 0;
  k->th = hzb_races_shaft(&s->r, ev);
  k->tho = hzb_races_outer(&s->r, ev);
  k->rel = turns ? k->th - k->tho : k->th;
  double turn = turns ? k->tho : 0.0; /* the outer race carries the cage with it */
  if (s->walk.n) { /* the cage lags and leads the kinematic angle by psi(theta) (physics.md 12.1) */
    double dpsi, psi = hzb_slip_eval(&s->walk, k->rel, &dpsi);
    k->base = turns ? s->cage * (k->rel + psi) + turn + s->phase : s->cage * (k->rel + psi) + s->phase;
    k->dphi = s->cage * (1.0 + dpsi);
    k->spin_th = s->spin * (k->rel + psi);
    k->spin_rate = s->spin * (1.0 + dpsi);
  } else {
    k->base = turns ? s->cage * k->rel + turn + s->phase : s->cage * k->rel + s->phase;
    k->dphi = s->cage;
    k->spin_th = s->spin * k->rel;
    k->spin_rate = s->spin;
  }
  k->c0 = cos(k->base);
  k->s0 = sin(k->base);
  if (s->ecc > 0) {
    k->ce = cos(k->th + s->ecc_phase);
    k->se = sin(k->th + s->ecc_phase);
  }
}

/* The ball's own wander in its pocket (physics.md 12.1): turns its direction, its angle and its
 * rate.  Kept out of ball_state so that the common path (no slip) stays small and inlined. */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static double ball_wander(const bearing* s, const cage_state* k, int i, ball* b, double phi) {
  double de, e = hzb_slip_eval(&s->jit[i], k->rel, &de), ce = cos(e), se = sin(e);
  double c = b->c * ce - b->s * se;
  b->s = b->s * ce + b->c * se;
  b->c = c;
  b->dphi += de;
  return phi + e;
}

/* Waviness (physics.md 15.4): material the raceways and the ball add to ball i's deflection at its
 * angle phi, and its derivatives with respect to the shaft and outer-race angles. */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static double ball_waviness(const bearing* s, const cage_state* k, int i, double phi, double dphi,
                            double* dth, double* dtho) {
  double d, w = 0.0;
  *dth = *dtho = 0.0;
  if (s->wo.n) { /* the outer race's point under the ball: phi - tho */
    w += hzb_slip_eval(&s->wo, phi - k->tho, &d);
    *dth += d * dphi;
    *dtho -= d * dphi;
  }
  if (s->wi.n) { /* the inner race's: phi - th */
    w += hzb_slip_eval(&s->wi, phi - k->th, &d);
    *dth += d * (dphi - 1.0);
    *dtho += d * (1.0 - dphi);
  }
  if (s->wb) { /* the ball's points facing the outer race and, half a turn on, the inner */
    double d2;
    w += hzb_slip_eval(&s->wb[i], k->spin_th, &d) + hzb_slip_eval(&s->wb[i], k->spin_th + M_PI, &d2);
    *dth += (d + d2) * k->spin_rate;
    *dtho -= (d + d2) * k->spin_rate;
  }
  return w;
}

/* the per-ball kernel of forces, jacobian and outputs: inlined into each (a call per ball costs
 * ~10 % of a bearing model's run) */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void ball_state(const bearing* s, const hze_eval* ev, const cage_state* k, int i, ball* b) {
  double dx, dy, dvx, dvy;
  hzb_races_relative(&s->r, ev, &dx, &dy, &dvx, &dvy);
  double dd = 0, drop = 0;
  double phi = k->base + 2.0 * M_PI * i / s->nb;
  b->dphi = k->dphi;
  b->c = k->c0 * s->ci[i] - k->s0 * s->si[i]; /* cos(base + 2 pi i / Nb) */
  b->s = k->s0 * s->ci[i] + k->c0 * s->si[i];
  if (s->jit) phi = ball_wander(s, k, i, b, phi);
  if (s->ndef) drop = defect_drop(s, i, phi, b->dphi, k, &dd);
  b->drop = drop;
  b->delta = dx * b->c + dy * b->s - s->half_clear - drop;
  b->ddelta_dth = b->dphi * (-dx * b->s + dy * b->c) - dd;
  b->rate = dvx * b->c + dvy * b->s; /* the term from dphi/dt is neglected (3.3) */
  b->drate_dth = b->dphi * (-dvx * b->s + dvy * b->c);
  b->ddelta_dtho = (1.0 - b->dphi) * (-dx * b->s + dy * b->c) + dd;
  b->drate_dtho = (1.0 - b->dphi) * (-dvx * b->s + dvy * b->c);
  if (s->ecc > 0) { /* the raceway's centre at e (cos, sin)(th + phase) from the journal's */
    double sn = b->s * k->ce - b->c * k->se; /* sin(phi - th - phase) */
    b->delta += s->ecc * (b->c * k->ce + b->s * k->se);
    b->ddelta_dth += s->ecc * sn * (1.0 - b->dphi);
    b->ddelta_dtho -= s->ecc * sn * (1.0 - b->dphi);
  }
  if (s->wavy) {
    double wth, wtho;
    b->delta += ball_waviness(s, k, i, phi, b->dphi, &wth, &wtho);
    b->ddelta_dth += wth;
    b->ddelta_dtho += wtho;
  }
  b->loaded = 0;
  b->q = 0.0;
  if (b->delta > 0) {
    b->q = s->k * b->delta * sqrt(b->delta) + s->c * b->rate;
    b->loaded = !s->clip || b->q > 0;
    if (!b->loaded) b->q = 0.0;
  }
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const bearing* s = impl;
  double fx = 0, fy = 0;
  cage_state k;
  cage_at(s, ev, &k);
  for (int i = 0; i < s->nb; i++) {
    ball b;
    ball_state(s, ev, &k, i, &b);
    fx += b.q * b.c;
    fy += b.q * b.s;
  }
  hzb_races_push(&s->r, f, fx, fy);
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const bearing* s = impl;
  cage_state k;
  cage_at(s, ev, &k);
  for (int i = 0; i < s->nb; i++) {
    ball b;
    ball_state(s, ev, &k, i, &b);
    if (!b.loaded) continue;
    double kq = 1.5 * s->k * sqrt(b.delta);
    hzb_load l = {b.c, b.s, b.dphi, b.q, kq, kq * b.ddelta_dth, kq * b.ddelta_dtho,
                  b.drate_dth, b.drate_dtho};
    hzb_races_jacobian(&s->r, s->c, &l, jac);
  }
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const bearing* s = impl;
  double fx = 0, fy = 0, qmax = 0;
  int nc = 0, on = 0;
  cage_state k;
  cage_at(s, ev, &k);
  for (int i = 0; i < s->nb; i++) {
    ball b;
    ball_state(s, ev, &k, i, &b);
    fx += b.q * b.c;
    fy += b.q * b.s;
    nc += b.q > 0;
    qmax = fmax(qmax, b.q);
    on += b.drop > 0;
  }
  out[0] = fx;
  out[1] = fy;
  out[2] = nc;
  out[3] = qmax;
  out[4] = on; /* kinematic: whatever the load, for labels and pass counting */
}

/* 2/5 K delta^2.5 per loaded ball: conservative while the ball angles are frozen (physics.md 7) */
static double energy(const void* impl, const hze_eval* ev) {
  const bearing* s = impl;
  double e = 0;
  cage_state k;
  cage_at(s, ev, &k);
  for (int i = 0; i < s->nb; i++) {
    ball b;
    ball_state(s, ev, &k, i, &b);
    if (b.delta > 0) e += 0.4 * s->k * b.delta * b.delta * sqrt(b.delta);
  }
  return e;
}

/* Characteristic frequencies at the run's mean shaft speed (physics.md 3.5). */
static void metadata(const void* impl, const hze_eval* ev, hze_meta* m) {
  const bearing* s = impl;
  double w = (s->r.th >= 0 ? ev->v[s->r.th] : s->r.speed) - (s->r.tho >= 0 ? ev->v[s->r.tho] : 0.0);
  hzb_bearing_geometry g = {s->nb, s->db, s->dm, "ball"};
  hzb_bearing_frequencies(m, &g, s->gamma, w);
  hze_meta_real(m, "k_contact", s->k, "N/m^1.5");
  hze_meta_real(m, "c_contact", s->c, "N*s/m");
  if (s->slip > 0) hze_meta_real(m, "slip", s->slip, "");
  if (s->jitter > 0) hze_meta_real(m, "ball_jitter", s->jitter, "rad");
  if (s->ecc > 0) hze_meta_real(m, "eccentricity", s->ecc, "m");
  if (s->wo.n) hze_meta_real(m, "waviness_outer", s->wavy_rms[0], "m");
  if (s->wi.n) hze_meta_real(m, "waviness_inner", s->wavy_rms[1], "m");
  if (s->wb) hze_meta_real(m, "waviness_ball", s->wavy_rms[2], "m");
  hzb_pits_describe(m, s->def, s->ndef, "ball");
}

const hze_type hze_ball_bearing_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "ball_bearing",
    .doc = "Deep-groove ball bearing: Hertzian ball contacts with clearance, cage kinematics from "
           "the shaft angle, localized defects on the races or a ball.",
    .params = params,
    .nparam = NPARAM,
    .check = check,
    .declare = declare,
    .destroy = destroy,
    .forces = forces,
    .jacobian = jacobian,
    .outputs = outputs,
    .energy = energy,
    .metadata = metadata,
};
