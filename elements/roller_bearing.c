/*
 * roller_bearing.c — cylindrical roller bearing (NU, N, NJ designs under radial load): line
 * contacts with radial clearance, cage kinematics from the shaft angle, localized defects on the
 * races or a roller, and an optional seeded cage slip (physics.md 10).
 *
 * Between an inner-race body and an outer-race body (x, y each; the outer may be ground).  Roller
 * i sits at phi_i = (omega_c/omega_s) theta_s + phi0 + 2 pi i / Z (+ the slip jitter), with
 * theta_s the rotation of the shaft that carries the inner race, read from the state.  Its
 * deflection is
 *     delta_i = (xs - xh) cos phi_i + (ys - yh) sin phi_i - c/2 - Delta_i           (9.2)
 * and it pushes with Q_i = K delta_i^(10/9) + C d(delta_i)/dt while delta_i > 0, clipped at
 * Q_i >= 0.  (fx, fy) = sum Q_i (cos phi_i, sin phi_i) acts on the outer race, the opposite on
 * the inner.
 *
 * K (9.1): Palmgren's line-contact law per race contact, Q = 8.06e4 l^(8/9) delta^(10/9) in N,
 * mm, i.e. 8.06e10 l^(8/9) N/m^(10/9) with l in m, scaled by E'/E'_steel so other materials
 * follow the dimensionally consistent form Q ~ E' l^(8/9) delta^(10/9); the inner and outer
 * contacts in series, K = [Ki^(-9/10) + Ko^(-9/10)]^(-10/9) = K1 / 2^(10/9).  Or given.
 * C = 2 zeta sqrt(m_roller k_lin) with k_lin = (10/9) K delta0^(1/9).
 *
 * Defects (9.3): a pit of width Wd and depth H across the raceway on the outer race (fixed at its
 * angle), the inner race (at its angle + theta_s) or one roller (meets the outer race when its
 * spin angle points outward and the inner race half a turn later: 2 x BSF).  While a roller is
 * over the pit its deflection drops by Delta = min(H, r - sqrt(r^2 - (Wd/2)^2)), r = D/2: the
 * roller's cross-section is a circle like the ball's, so the drop is the same sagitta.
 * Profiles `rect` and `halfsine` as in ball_bearing.
 *
 * Slip (9.4): `slip` > 0 adds a seeded, band-limited jitter to the cage phase (and a smaller
 * independent one to each roller in its pocket), a smooth function of the shaft angle built at
 * compile time — see the slip section below (slip_jitter, slip_roller, slip_build).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "hertz_element.h"
#include "rolling_bearing.h"

#define SLIP_CAGE_TERMS 16  /* sinusoids in the cage's phase jitter */
#define SLIP_ROLLER_TERMS 4 /* sinusoids in each roller's jitter in its pocket */

/* a defect record: the fields both bearings have (HZB_PIT_*), then this one's */
enum {
  D_ROLLER = HZB_PIT_WHICH,
  D_LENGTH, /* the roller's own: the pit's axial extent */
  D_NFIELD
};

enum { STIFF_PALMGREN, STIFF_GIVEN };

static const hze_param defect_fields[D_NFIELD] = {
    [HZB_PIT_RACE] = {"race", HZE_ENUM, "", 0, 0, 0, HZE_REQUIRED, "outer|inner|roller|ball",
                "where the pit is (ball: the same as roller, so a model can switch bearing type "
                "without renaming its faults)", NULL, 0},
    [HZB_PIT_WIDTH] = {"width", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
                 "circumferential width Wd", NULL, 0},
    [HZB_PIT_DEPTH] = {"depth", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
                 "depth H", NULL, 0},
    [HZB_PIT_ANGLE] = {"angle", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "centre: outer race, fixed; inner race, at t = 0 (turns with the shaft); roller, "
                 "spin phase", NULL, 0},
    [HZB_PIT_PROFILE] = {"profile", HZE_ENUM, "", 0, 0, 0, 0, "rect|halfsine|step|edge",
                   "drop across the pit: step with C1 edges, half-sine, the exact step, or edge (a "
                   "gradual entry, re-stressed at the exit edge)", NULL, 0},
    [D_ROLLER] = {"roller", HZE_INT, "", 1, 1, 1000, 0, NULL,
                  "which roller (roller defects), 1-based", NULL, 0},
    [D_LENGTH] = {"length", HZE_REAL, "m", 0, 0, HUGE_VAL, 0, NULL,
                  "axial extent of the pit; 0 or >= roller_length: across the whole roller", NULL, 0},
};

enum {
  P_INNER,
  P_OUTER,
  P_SHAFT,
  P_SPEED,
  P_NR,
  P_DR,
  P_LR,
  P_DM,
  P_CLEARANCE,
  P_METHOD,
  P_K,
  P_E,
  P_NU,
  P_RHO,
  P_ZETA,
  P_DELTA0,
  P_C,
  P_CLIP,
  P_PHASE,
  P_DEFECTS,
  P_CURVATURE,
  P_SLIP,
  P_SEED,
  P_OUTER_SHAFT,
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
    [P_NR] = {"n_rollers", HZE_INT, "", 0, 1, 200, HZE_REQUIRED, NULL, "number of rollers Z", NULL, 0},
    [P_DR] = {"roller_diameter", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE,
              NULL, "roller diameter D", NULL, 0},
    [P_LR] = {"roller_length", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE,
              NULL, "effective roller length l (the straight part in contact)", NULL, 0},
    [P_DM] = {"pitch_diameter", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE,
              NULL, "pitch diameter dm", NULL, 0},
    [P_CLEARANCE] = {"clearance", HZE_REAL, "m", 0, 0, 1e-3, 0, NULL, "diametral clearance c", NULL, 0},
    [P_METHOD] = {"stiffness", HZE_ENUM, "", 0, 0, 0, 0, "palmgren|given", "how K is found", NULL, 0},
    [P_K] = {"k_contact", HZE_REAL, "N/m^(10/9)", 0, 0, HUGE_VAL,
             HZE_MIN_EXCLUSIVE | HZE_REQUIRED_WHEN, NULL,
             "combined roller stiffness K; required when stiffness = \"given\"", NULL, 0},
    [P_E] = {"E", HZE_REAL, "Pa", 206e9, 0, HUGE_VAL, HZE_MIN_EXCLUSIVE, NULL,
             "Young's modulus (scales Palmgren's steel constant by E')", NULL, 0},
    [P_NU] = {"nu", HZE_REAL, "", 0.3, 0, 0.5, HZE_MAX_EXCLUSIVE, NULL, "Poisson's ratio", NULL, 0},
    [P_RHO] = {"density", HZE_REAL, "kg/m^3", 7850, 0, HUGE_VAL, HZE_MIN_EXCLUSIVE, NULL,
               "roller density (roller mass for the damping)", NULL, 0},
    [P_ZETA] = {"zeta", HZE_REAL, "", 0.05, 0, 10, 0, NULL, "contact damping ratio at delta0", NULL, 0},
    [P_DELTA0] = {"delta0", HZE_REAL, "m", 5e-6, 0, 1e-3, HZE_MIN_EXCLUSIVE, NULL,
                  "reference deflection for the linearised damping", NULL, 0},
    [P_C] = {"c_contact", HZE_REAL, "N*s/m", 0, 0, HUGE_VAL, 0, NULL,
             "contact damping per roller, overrides zeta when given", NULL, 0},
    [P_CLIP] = {"clip", HZE_BOOL, "", 1, 0, 1, 0, NULL,
                "clip Q >= 0: a contact pushes, never pulls", NULL, 0},
    [P_PHASE] = {"cage_phase", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "angle of roller 1 at theta_s = 0", NULL, 0},
    [P_DEFECTS] = {"defects", HZE_RECORDS, "", 0, 0, 0, 0, NULL,
                   "localized defects: {race=, width=, depth=, angle=, profile=, roller=}",
                   defect_fields, D_NFIELD},
    [P_CURVATURE] = {"race_curvature", HZE_BOOL, "", 0, 0, 1, 0, NULL,
                     "correct the drop for the race's curvature (outer smaller, inner larger)", NULL, 0},
    [P_SLIP] =
        {"slip", HZE_REAL, "", 0, 0, 0.2, 0, NULL,
         "RMS relative jitter of the cage speed (0: pure rolling; measured bearings 0.01-0.02)", NULL, 0},
    [P_SEED] = {"seed", HZE_INT, "", 1, 0, 2147483647, 0, NULL,
                "seed of the slip jitter: the same seed gives the same jitter", NULL, 0},
    [P_OUTER_SHAFT] = {"outer_shaft", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                       "rotation carrying the outer race (a planet bearing: the planet's theta); "
                       "omitted: the outer race does not turn", NULL, 0},
};

/* A band-limited phase jitter: sum_k a_k sin(nu_k theta + psi_k), theta the shaft angle. */
typedef struct jitter {
  int n;
  const double* a;   /* (n) amplitudes, rad */
  const double* nu;  /* (n) cycles per shaft revolution */
  const double* psi; /* (n) phases, rad */
} jitter;

typedef struct bearing {
  hzb_races r;
  int nr, clip;
  double dr, lr, dm, gamma, half_clear;
  double cage; /* omega_cage / omega_shaft */
  double spin; /* roller spin relative to the cage per shaft radian, (dm/2D)(1 - gamma^2) */
  double k, c, phase;
  double k1; /* one race contact (metadata) */
  double slip;
  int ndef;
  hzb_pit def[HZB_MAX_PITS];
  double* ci; /* (nr) cos and sin of 2 pi i / Z */
  double* si;
  double* slip_tab; /* 3 SLIP_CAGE_TERMS (a, nu, psi) + nr 2 SLIP_ROLLER_TERMS (A, B); NULL if no
                       slip */
  jitter cage_j;
  double roller_nu[SLIP_ROLLER_TERMS]; /* the rollers' jitter frequencies, cycles/rev (shared) */
  const double* roller_ab; /* (nr x SLIP_ROLLER_TERMS x 2) sin and cos coefficients, rad */
} bearing;

/* ---- contact stiffness (physics.md 10.1) ---------------------------------------------------- */

/* Palmgren's constant, 8.06e4 N/mm^(10/9) per mm^(8/9) of roller length, in SI: the mm powers add
 * up to 10/9 + 8/9 = 2, so 8.06e4 * 1e6 = 8.06e10 N/m^(10/9) per m^(8/9). */
#define PALMGREN_SI 8.06e10
#define PALMGREN_E_REF (206e9 / (1.0 - 0.3 * 0.3)) /* the steel Palmgren's constant describes */

/* Exposed for tests and docs: one race contact k1 and the series combination of two. */
double hze_roller_bearing_stiffness(double length, double E, double nu, double* k1);
double hze_roller_bearing_stiffness(double length, double E, double nu, double* k1) {
  double ep = E / (1.0 - nu * nu);
  *k1 = PALMGREN_SI * (ep / PALMGREN_E_REF) * pow(length, 8.0 / 9.0);
  double ki = *k1, ko = *k1; /* Palmgren's law does not depend on the race's curvature */
  return pow(pow(ki, -0.9) + pow(ko, -0.9), -10.0 / 9.0);
}

/* ---- slip: a seeded, band-limited jitter of the cage phase (physics.md 10.4) -----------------
 * The cage angle becomes cage*theta + J(theta), each roller's adds J_i(theta).  J is a sum of
 * SLIP_CAGE_TERMS sinusoids in the shaft angle with log-spaced frequencies of 0.02-0.5 cycles per
 * shaft revolution and seeded random phases, scaled so that the RMS of dJ/dtheta is slip * cage:
 * the cage speed wanders by `slip` (RMS) about its kinematic value, its mean unchanged.  J_i has
 * SLIP_ROLLER_TERMS terms at 1-4 cycles per revolution with the same speed RMS: a roller wanders
 * in its pocket by about 7e-4 rad RMS at slip 0.02.  Smooth (an implicit integrator sees a smooth
 * force), a pure function of the state (so the Jacobian is exact), nothing stochastic at run time.
 * The rollers' terms share their frequencies and amplitudes (each roller has its own phases), so
 * the forces cost SLIP_CAGE_TERMS sines and SLIP_ROLLER_TERMS sines and cosines per evaluation,
 * whatever the number of rollers.
 * slip_jitter and slip_roller are the only functions the element calls; to use another phase
 * process, replace them (and slip_build, which draws the tables). */
static double slip_jitter(const jitter* j, double th, double* dth) {
  double sum = 0.0, d = 0.0;
  for (int k = 0; k < j->n; k++) {
    double w = 2.0 * M_PI * j->nu[k], x = w * th + j->psi[k];
    sum += j->a[k] * sin(x);
    if (dth) d += j->a[k] * w * cos(x); /* only the Jacobian needs the rates */
  }
  if (dth) *dth = d;
  return sum;
}

/* J_i and dJ_i/dtheta from the shared sin/cos of the rollers' frequencies at this shaft angle */
static double slip_roller(const bearing* s, const double* sn, const double* cs, int i,
                          double* dth) {
  const double* ab = s->roller_ab + (size_t)i * 2 * SLIP_ROLLER_TERMS;
  double sum = 0.0, d = 0.0;
  for (int k = 0; k < SLIP_ROLLER_TERMS; k++) {
    double w = 2.0 * M_PI * s->roller_nu[k], A = ab[2 * k], B = ab[2 * k + 1];
    sum += A * sn[k] + B * cs[k];
    d += w * (A * cs[k] - B * sn[k]);
  }
  if (dth) *dth = d;
  return sum;
}

/* sin and cos of a roller's jitter angle, |x| <= sum |a_k| <= 0.45 slip cage <= 0.045 rad by
 * construction: the Taylor series to x^7 is exact to rounding there (x^9/9! < 1e-17) */
static void small_sincos(double x, double* sn, double* cs) {
  if (fabs(x) > 0.05) {
    *sn = sin(x), *cs = cos(x);
    return;
  }
  double x2 = x * x;
  *sn = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0)));
  *cs = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0)));
}



/* n terms, frequencies log-spaced in [lo, hi] cycles/rev (one per stratum), speed RMS `rms` */
static void jitter_fill(double* a, double* nu, double* psi, int n, double lo, double hi, double rms,
                        uint64_t* rng) {
  for (int k = 0; k < n; k++) {
    nu[k] = lo * pow(hi / lo, (k + hze_rng_uniform(rng)) / n);
    psi[k] = 2.0 * M_PI * hze_rng_uniform(rng);
    /* a_k w_k = rms sqrt(2/n): sum of (a_k w_k)^2 / 2 = rms^2 */
    a[k] = rms * sqrt(2.0 / n) / (2.0 * M_PI * nu[k]);
  }
}

static int slip_build(hze_build* b, bearing* s) {
  const size_t nt = 3 * SLIP_CAGE_TERMS + (size_t)s->nr * 2 * SLIP_ROLLER_TERMS;
  s->slip_tab = hze_alloc(b, nt, sizeof *s->slip_tab);
  if (!s->slip_tab) return 1;
  double *a = s->slip_tab, *nu = a + SLIP_CAGE_TERMS, *psi = nu + SLIP_CAGE_TERMS;
  double* ab = psi + SLIP_CAGE_TERMS;
  uint64_t rng = 0x5EEDull ^ ((uint64_t)hze_int(b, P_SEED) << 17);
  double rms = s->slip * s->cage;
  jitter_fill(a, nu, psi, SLIP_CAGE_TERMS, 0.02, 0.5, rms, &rng);
  s->cage_j = (jitter){SLIP_CAGE_TERMS, a, nu, psi};
  double ar[SLIP_ROLLER_TERMS], pr[SLIP_ROLLER_TERMS];
  jitter_fill(ar, s->roller_nu, pr, SLIP_ROLLER_TERMS, 1.0, 4.0, rms, &rng);
  for (int i = 0; i < s->nr; i++)
    for (int k = 0; k < SLIP_ROLLER_TERMS;
         k++) { /* a sin(x + psi) = a cos(psi) sin x + a sin(psi) cos x */
      double ph = 2.0 * M_PI * hze_rng_uniform(&rng);
      ab[(i * SLIP_ROLLER_TERMS + k) * 2] = ar[k] * cos(ph);
      ab[(i * SLIP_ROLLER_TERMS + k) * 2 + 1] = ar[k] * sin(ph);
    }
  s->roller_ab = ab;
  return 0;
}

/* ---- declare ------------------------------------------------------------------------------ */

static int check(hze_build* b) {
  double dr = hze_real(b, P_DR), dm = hze_real(b, P_DM);
  if (!(dr < dm))
    return hze_fail(b, P_DR, "%g m is not smaller than the pitch diameter %g m", dr, dm);
  hzb_bearing_geometry g = {hze_int(b, P_NR), dr, dm, "roller"};
  if (hzb_bearing_fits(b, P_NR, &g)) return 1;
  if (hze_enum(b, P_METHOD) == STIFF_GIVEN && !hze_is_set(b, P_K))
    return hze_fail(b, P_K, "is required when stiffness = \"given\"");
  return hzb_pits_check(b, P_DEFECTS, D_NFIELD, &g);
}

static int declare(hze_build* b, void** impl) {
  bearing* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  if (hzb_races_bind(b, &s->r, P_INNER, P_OUTER, P_SHAFT, P_OUTER_SHAFT, P_SPEED)) return 1;
  s->nr = hze_int(b, P_NR);
  s->dr = hze_real(b, P_DR);
  s->lr = hze_real(b, P_LR);
  s->dm = hze_real(b, P_DM);
  s->gamma = s->dr / s->dm;
  s->half_clear = 0.5 * hze_real(b, P_CLEARANCE);
  s->cage = 0.5 * (1 - s->gamma);
  s->spin = (s->dm / (2 * s->dr)) * (1 - s->gamma * s->gamma);
  s->phase = hze_real(b, P_PHASE);
  s->clip = hze_bool(b, P_CLIP);
  double k1;
  double kpal = hze_roller_bearing_stiffness(s->lr, hze_real(b, P_E), hze_real(b, P_NU), &k1);
  if (hze_enum(b, P_METHOD) == STIFF_GIVEN) {
    s->k = hze_real(b, P_K);
    s->k1 = s->k * pow(2.0, 10.0 / 9.0);
  } else {
    s->k = kpal;
    s->k1 = k1;
  }
  if (hze_is_set(b, P_C)) {
    s->c = hze_real(b, P_C);
  } else {
    double mr = hze_real(b, P_RHO) * 0.25 * M_PI * s->dr * s->dr * s->lr;
    double klin = (10.0 / 9.0) * s->k * pow(hze_real(b, P_DELTA0), 1.0 / 9.0);
    s->c = 2.0 * hze_real(b, P_ZETA) * sqrt(mr * klin);
  }
  hzb_bearing_geometry g = {s->nr, s->dr, s->dm, "roller"};
  s->ndef = hzb_pits_build(b, P_DEFECTS, D_NFIELD, &g, hze_bool(b, P_CURVATURE), D_LENGTH, s->lr,
                           s->def);
  s->ci = hze_alloc(b, (size_t)s->nr, sizeof *s->ci);
  s->si = hze_alloc(b, (size_t)s->nr, sizeof *s->si);
  if (!s->ci || !s->si) return 1;
  for (int i = 0; i < s->nr; i++) {
    s->ci[i] = cos(2.0 * M_PI * i / s->nr);
    s->si[i] = sin(2.0 * M_PI * i / s->nr);
  }
  s->slip = hze_real(b, P_SLIP);
  if (s->slip > 0 && slip_build(b, s)) return 1;
  hze_output(b, "fx", "N");
  hze_output(b, "fy", "N");
  hze_output(b, "rollers_in_contact", "");
  hze_output(b, "max_roller_load", "N");
  hze_output(b, "rollers_on_defect", "");
  hze_output(b, "max_deflection", "m");
  return 0;
}

static void destroy(void* impl) {
  bearing* s = impl;
  if (!s) return;
  free(s->ci);
  free(s->si);
  free(s->slip_tab);
  free(s);
}

/* ---- per-roller kinematics ------------------------------------------------------------------ */

/* what all rollers share in one evaluation */
typedef struct cage_state {
  double th;              /* shaft angle */
  double tho, rel;        /* outer race angle (0 when it does not turn), th - tho: the slip and
                             the defects follow the races' relative rotation */
  double base, rate;      /* cage angle (roller 1 without its own jitter), d/dtheta */
  double spin, spin_rate; /* roller spin phase per shaft angle, and d/dtheta */
  double c0, s0;
  double rsin[SLIP_ROLLER_TERMS], rcos[SLIP_ROLLER_TERMS]; /* the rollers' slip terms (slip > 0) */
  int rates; /* compute the d/dtheta of the slip jitter (the Jacobian needs them, forces do not) */
} cage_state;

/* The cage turns at cage * inner + (1 - cage) * outer: by cage * rel from the outer race
 * (physics.md 13.3).  Per outer-race radian the cage turns by 1 - rate and the spin by
 * -spin_rate: d/d tho of a defect's drop is minus its d/d th. */
static void cage_at(const bearing* s, const hze_eval* ev, cage_state* k, int rates) {
  k->th = hzb_races_shaft(&s->r, ev);
  k->tho = hzb_races_outer(&s->r, ev);
  k->rel = s->r.tho >= 0 ? k->th - k->tho : k->th;
  k->rates = rates;
  double j = 0.0, dj = 0.0;
  if (s->slip > 0) {
    j = slip_jitter(&s->cage_j, k->rel, rates ? &dj : NULL);
    for (int m = 0; m < SLIP_ROLLER_TERMS; m++) {
      k->rsin[m] = sin(2.0 * M_PI * s->roller_nu[m] * k->rel);
      k->rcos[m] = cos(2.0 * M_PI * s->roller_nu[m] * k->rel);
    }
  }
  k->base = s->r.tho >= 0 ? s->cage * k->rel + j + k->tho + s->phase : s->cage * k->rel + j + s->phase;
  k->rate = s->cage + dj;
  /* the rollers roll on the outer race with the cage: their spin follows the cage's jitter */
  k->spin = s->spin * (k->rel + j / s->cage);
  k->spin_rate = s->spin * (1.0 + dj / s->cage);
  k->c0 = cos(k->base);
  k->s0 = sin(k->base);
}

/* The defects under roller i at angle phi (d phi/d theta = rate).  Pits across the whole roller
 * add up into the returned drop (and *dth, its theta-derivative); a pit over part of the length
 * makes that part of the line contact a separate, parallel slice (physics.md 10.3): its fraction,
 * extra drop and derivative go to p (at most 2 per defect). */
typedef struct slices {
  int n;
  double w[2 * HZB_MAX_PITS], drop[2 * HZB_MAX_PITS], ddth[2 * HZB_MAX_PITS];
} slices;

static double defect_drop(const bearing* s, const cage_state* k, int i, double phi, double rate,
                          double* dth, slices* p) {
  double sum = 0.0;
  *dth = 0.0;
  p->n = 0;
  for (int m = 0; m < s->ndef; m++) {
    const hzb_pit* d = &s->def[m];
    double off[2], r, h, dh;
    int noff = hzb_pit_offsets(d, i, phi, rate, k->th, k->tho, k->spin, k->spin_rate, off, &r);
    for (int j = 0; j < noff; j++) {
      if (!hzb_pit_depth(d, off[j], r, &h, &dh)) continue;
      if (d->frac >= 1.0) {
        sum += h;
        *dth += dh;
      } else {
        p->w[p->n] = d->frac;
        p->drop[p->n] = h;
        p->ddth[p->n++] = dh;
      }
    }
  }
  return sum;
}

typedef struct roller {
  double c, s, rate, delta, vel, dvel_dth, q, kq, kth;
  double dvel_dtho, ktho; /* the same with respect to the outer race's rotation */
  double pe; /* potential energy of the slices in contact, (9/19) K w delta^(19/9) each */
  int loaded, on_defect;
} roller;

/* K w delta^(10/9) of one slice, with its delta-derivative (0 when the slice is open) */
static double slice_load(double K, double w, double delta, double* dq) {
  if (delta <= 0) {
    *dq = 0.0;
    return 0.0;
  }
  double r9 = cbrt(cbrt(delta)); /* delta^(1/9) */
  *dq = (10.0 / 9.0) * K * w * r9;
  return K * w * delta * r9;
}

static void roller_state(const bearing* s, const hze_eval* ev, const cage_state* k, int i,
                         roller* b) {
  double dx, dy, dvx, dvy;
  hzb_races_relative(&s->r, ev, &dx, &dy, &dvx, &dvy);
  double phi_off = 2.0 * M_PI * i / s->nr;
  b->c = k->c0 * s->ci[i] - k->s0 * s->si[i]; /* cos(base + 2 pi i / Z) */
  b->s = k->s0 * s->ci[i] + k->c0 * s->si[i];
  b->rate = k->rate;
  if (s->slip > 0) { /* the roller's own wander in its pocket */
    double dj = 0.0, j = slip_roller(s, k->rsin, k->rcos, i, k->rates ? &dj : NULL), sj, cj;
    small_sincos(j, &sj, &cj);
    double c = b->c;
    b->c = c * cj - b->s * sj;
    b->s = b->s * cj + c * sj;
    b->rate += dj;
    phi_off += j;
  }
  double dd = 0;
  slices p;
  p.n = 0;
  double drop = s->ndef ? defect_drop(s, k, i, k->base + phi_off, b->rate, &dd, &p) : 0.0;
  b->on_defect = drop > 0 || p.n > 0;
  /* the whole length's approach; slices over partial pits lose their extra drop */
  double d0 = dx * b->c + dy * b->s - s->half_clear - drop;
  double d0_dth = b->rate * (-dx * b->s + dy * b->c) - dd;
  double d0_dtho = (1.0 - b->rate) * (-dx * b->s + dy * b->c) + dd;
  b->vel = dvx * b->c + dvy * b->s; /* the term from dphi/dt is neglected (as in 3.3) */
  b->dvel_dth = b->rate * (-dvx * b->s + dvy * b->c);
  b->dvel_dtho = (1.0 - b->rate) * (-dvx * b->s + dvy * b->c);
  double w0 = 1.0, dq;
  for (int m = 0; m < p.n; m++) w0 -= p.w[m];
  w0 = fmax(w0, 0.0);
  double el = slice_load(s->k, w0, d0, &dq);
  b->pe = d0 > 0 ? d0 * el : 0.0;
  b->kq = dq;
  b->kth = dq * d0_dth;
  b->ktho = dq * d0_dtho;
  b->delta = w0 > 0 ? d0 : -HUGE_VAL;
  for (int m = 0; m < p.n; m++) {
    double dm = d0 - p.drop[m];
    double lm = slice_load(s->k, p.w[m], dm, &dq);
    el += lm;
    if (dm > 0) b->pe += dm * lm;
    b->kq += dq;
    b->kth += dq * (d0_dth - p.ddth[m]);
    b->ktho += dq * (d0_dtho + p.ddth[m]);
    b->delta = fmax(b->delta, dm);
  }
  b->pe *= 9.0 / 19.0;
  b->loaded = 0;
  b->q = 0.0;
  if (b->delta > 0) {
    b->q = el + s->c * b->vel;
    b->loaded = !s->clip || b->q > 0;
    if (!b->loaded) b->q = 0.0;
  }
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const bearing* s = impl;
  double fx = 0, fy = 0;
  cage_state k;
  cage_at(s, ev, &k, 0);
  for (int i = 0; i < s->nr; i++) {
    roller b;
    roller_state(s, ev, &k, i, &b);
    fx += b.q * b.c;
    fy += b.q * b.s;
  }
  hzb_races_push(&s->r, f, fx, fy);
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const bearing* s = impl;
  cage_state k;
  cage_at(s, ev, &k, 1);
  for (int i = 0; i < s->nr; i++) {
    roller b;
    roller_state(s, ev, &k, i, &b);
    if (!b.loaded) continue;
    hzb_load l = {b.c, b.s, b.rate, b.q, b.kq, b.kth, b.ktho, b.dvel_dth, b.dvel_dtho};
    hzb_races_jacobian(&s->r, s->c, &l, jac);
  }
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const bearing* s = impl;
  double fx = 0, fy = 0, qmax = 0, dmax = -HUGE_VAL;
  int nc = 0, on = 0;
  cage_state k;
  cage_at(s, ev, &k, 0);
  for (int i = 0; i < s->nr; i++) {
    roller b;
    roller_state(s, ev, &k, i, &b);
    fx += b.q * b.c;
    fy += b.q * b.s;
    nc += b.q > 0;
    qmax = fmax(qmax, b.q);
    dmax = fmax(dmax, b.delta);
    on += b.on_defect; /* kinematic: whatever the load, for labels and pass counting */
  }
  out[0] = fx;
  out[1] = fy;
  out[2] = nc;
  out[3] = qmax;
  out[4] = on;
  out[5] = dmax;
}

static double energy(const void* impl, const hze_eval* ev) {
  const bearing* s = impl;
  double e = 0;
  cage_state k;
  cage_at(s, ev, &k, 0);
  for (int i = 0; i < s->nr; i++) {
    roller b;
    roller_state(s, ev, &k, i, &b);
    e += b.pe; /* conservative while the rollers are frozen */
  }
  return e;
}

/* Characteristic frequencies at the run's mean shaft speed (physics.md 10.5; the same closed forms
 * as 3.5 with a zero contact angle). */
static void metadata(const void* impl, const hze_eval* ev, hze_meta* m) {
  const bearing* s = impl;
  double w = (s->r.th >= 0 ? ev->v[s->r.th] : s->r.speed) - (s->r.tho >= 0 ? ev->v[s->r.tho] : 0.0);
  hzb_bearing_geometry g = {s->nr, s->dr, s->dm, "roller"};
  hzb_bearing_frequencies(m, &g, s->gamma, w);
  hze_meta_real(m, "k_contact", s->k, "N/m^(10/9)");
  hze_meta_real(m, "k_race_contact", s->k1, "N/m^(10/9)");
  hze_meta_real(m, "c_contact", s->c, "N*s/m");
  hze_meta_real(m, "slip", s->slip, "");
  hzb_pits_describe(m, s->def, s->ndef, "roller");
}

const hze_type hze_roller_bearing_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "roller_bearing",
    .doc =
        "Cylindrical roller bearing: line contacts (Palmgren, exponent 10/9) with clearance, "
        "cage kinematics from the shaft angle, localized defects on the races or a roller, "
        "optional seeded cage slip.",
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
