/*
 * gear_mesh.c — spur gear pair with time-varying mesh stiffness, contact loss, backlash and tooth
 * spall (physics.md 2).
 *
 * Stiffness.  Each tooth is a non-uniform cantilever on its base circle; the potential energy
 * method gives its bending, shear and axial compliances as integrals over the involute profile
 * (2.2), plus the straight part below the base circle when the root circle lies inside it (2.3),
 * plus the fillet-foundation compliance of Sainsot, Velex & Duverger (2.4), plus the Hertz
 * contact.  Per pair 1/k = 1/kh + sum over both teeth of (1/kb + 1/ks + 1/ka + 1/kf); the mesh
 * stiffness Km is the sum over the pairs in contact (2.5).  It depends on the pinion angle only,
 * so it is tabulated at compile time over a whole pinion revolution (so that a fault on one tooth
 * is in it; over lcm(Z1, Z2) mesh periods when a gear tooth is spalled) and interpolated at run
 * time by a monotone cubic (C1, no overshoot at the pair-entry jumps), with its slope for the
 * Jacobian.
 *
 * Convention (2.6): X from pinion to gear, Y tangential, both angles positive counter-clockwise,
 * the pinion drives.  n = (sin a0, cos a0) is both the projection of the deflection and the
 * direction of the force of the pinion on the gear:
 *     delta = (Xp - Xg) sin a0 + (Yp - Yg) cos a0 + Rbp thp + Rbg thg
 *     Fm = Km delta + Cm delta' for delta > 0 (clipped Fm >= 0), 0 otherwise;
 *     with backlash b, the back flanks push when delta < -b: Fm = Km (delta + b) + Cm delta' <= 0.
 *     pinion gets (-Fm sin a0, -Fm cos a0, -Fm Rbp); gear (+Fm sin a0, +Fm cos a0, -Fm Rbg).
 * In steady running thg' = -(Rbp/Rbg) thp'.
 * Any layout (physics.md 13.1): the centre line points along beta (bodies' positions or
 * centre_angle; 0 above), the cw faces have the mirrored line of action and deflection
 *     delta2 = (qp - qg) . n2 - Rbp thp - s Rbg thg,  s = +1 external, -1 internal (ring),
 * their own stiffness phase (k_cw(thp) = k_ccw(phase2 - thp)) and spalls; with backlash the more
 * compressed flank touches, without it the contact is one-sided on `loaded_flank`.  A `carrier`
 * turns the centre line (9.3).  Optional: the Lagrangian term -1/2 K'(thp) delta^2
 * on the pinion's rotation (Oh, Grosh & Barber 2005), off by default like the reference paper.
 *
 * Tooth numbering: at thp = 0 pinion tooth 1 enters contact at its root with gear tooth 1; teeth
 * of both gears are numbered in the order they come into mesh.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gear_mesh.h"
#include "hertz_element.h"

extern const hze_type hze_gear_mesh_type;

#define MAX_SPALLS 8
#define MAX_PAIRS 4

enum { S_MEMBER, S_TOOTH, S_WIDTH, S_DEPTH, S_LENGTH, S_START, S_SECTION, S_FLANK, S_NFIELD };

static const hze_param spall_fields[S_NFIELD] = {
    [S_MEMBER] = {"member", HZE_ENUM, "", 0, 0, 0, 0, "pinion|gear", "which gear", NULL, 0},
    [S_TOOTH] = {"tooth", HZE_INT, "", 1, 1, 10000, 0, NULL, "tooth number, 1-based", NULL, 0},
    [S_WIDTH] = {"width", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
                 "extent across the face Ws (>= the mesh width: the pair carries nothing there)", NULL, 0},
    [S_DEPTH] = {"depth", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL, "depth h", NULL, 0},
    [S_LENGTH] = {"length", HZE_REAL, "m", 0, 0, HUGE_VAL, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL,
                  "extent along the profile S", NULL, 0},
    [S_START] = {"start", HZE_REAL, "m", -1, -1, HUGE_VAL, 0, NULL,
                 "involute arc length from the base circle where it begins (-1: centred on the pitch point)", NULL, 0},
    [S_SECTION] = {"section", HZE_ENUM, "", 0, 0, 0, 0, "exact|seed",
                   "reduced section: exact (with offset terms) or the reference paper's Eqs. 43-45", NULL, 0},
    [S_FLANK] = {"flank", HZE_ENUM, "", 0, 0, 0, 0, "ccw|cw",
                 "tooth face: ccw (loaded when the driver turns counter-clockwise) or cw", NULL, 0},
};

enum {
  P_PINION, P_GEAR, P_MODULE, P_Z1, P_Z2, P_ALPHA, P_HA, P_CC, P_WIDTH, P_E, P_NU, P_BORE1,
  P_BORE2, P_ZETA, P_DAMPING, P_BACKLASH, P_CLIP, P_LAGRANGE, P_FILLET, P_THETAF, P_CONSTANT,
  P_POINTS, P_SPALLS, P_CENTRE, P_POS1, P_POS2, P_CARRIER, P_INTERNAL, P_KCONST, P_RB1, P_RB2,
  P_FLANK, P_LINEAR, P_PHASE, NPARAM
};

static const hze_param params[NPARAM] = {
    [P_PINION] = {"pinion", HZE_BODY, "", 0, 0, 0, HZE_REQUIRED, NULL, "driving gear body (x, y, theta)", NULL, 0},
    [P_GEAR] = {"gear", HZE_BODY, "", 0, 0, 0, HZE_REQUIRED, NULL, "driven gear body (x, y, theta)", NULL, 0},
    [P_MODULE] = {"module", HZE_REAL, "m", 0, 0, 1, HZE_REQUIRED | HZE_MIN_EXCLUSIVE, NULL, "module m", NULL, 0},
    [P_Z1] = {"z_pinion", HZE_INT, "", 0, 1, 10000, HZE_REQUIRED, NULL, "pinion tooth count Z1", NULL, 0},
    [P_Z2] = {"z_gear", HZE_INT, "", 0, 1, 10000, HZE_REQUIRED, NULL, "gear tooth count Z2", NULL, 0},
    [P_ALPHA] = {"pressure_angle", HZE_REAL, "rad", 20 * M_PI / 180, 0.17, 0.53, 0, NULL,
                 "pressure angle a0 (10-30 deg)", NULL, 0},
    [P_HA] = {"addendum", HZE_REAL, "", 1.0, 0.5, 1.5, 0, NULL, "addendum coefficient ha*", NULL, 0},
    [P_CC] = {"clearance_coef", HZE_REAL, "", 0.25, 0.0, 0.5, 0, NULL, "tip clearance coefficient c*", NULL, 0},
    [P_WIDTH] = {"width", HZE_REAL, "m", 0, 0, 1, HZE_MIN_EXCLUSIVE | HZE_REQUIRED_WHEN, NULL,
                 "mesh (contact) face width W; required without a constant `stiffness`", NULL, 0},
    [P_E] = {"E", HZE_REAL, "Pa", 206e9, 0, HUGE_VAL, HZE_MIN_EXCLUSIVE, NULL, "Young's modulus", NULL, 0},
    [P_NU] = {"nu", HZE_REAL, "", 0.3, 0, 0.5, HZE_MAX_EXCLUSIVE, NULL, "Poisson's ratio", NULL, 0},
    [P_BORE1] = {"bore_pinion", HZE_REAL, "m", 0, 0, 1, HZE_MIN_EXCLUSIVE | HZE_REQUIRED_WHEN, NULL,
                 "pinion bore (hub) radius r_int, for the fillet foundation; required without a "
                 "constant `stiffness`", NULL, 0},
    [P_BORE2] = {"bore_gear", HZE_REAL, "m", 0, 0, 1, HZE_MIN_EXCLUSIVE | HZE_REQUIRED_WHEN, NULL,
                 "gear bore (hub) radius; required without a constant `stiffness`, unless `internal`",
                 NULL, 0},
    [P_ZETA] = {"damping_ratio", HZE_REAL, "", 0.07, 0, 10, 0, NULL,
                "mesh damping ratio zeta_m: Cm = 2 zeta sqrt(mean Km * me)", NULL, 0},
    [P_DAMPING] = {"damping", HZE_REAL, "N*s/m", 0, 0, HUGE_VAL, 0, NULL,
                   "mesh damping Cm, overrides damping_ratio when given", NULL, 0},
    [P_BACKLASH] = {"backlash", HZE_REAL, "m", HUGE_VAL, 0, HUGE_VAL, 0, NULL,
                    "backlash b along the line of action; default none (one-sided contact)", NULL, 0},
    [P_CLIP] = {"clip", HZE_BOOL, "", 1, 0, 1, 0, NULL, "clip the force so that a contact never pulls", NULL, 0},
    [P_LAGRANGE] = {"lagrange_term", HZE_BOOL, "", 0, 0, 1, 0, NULL,
                    "add -1/2 K'(thp) delta^2 to the pinion's rotation", NULL, 0},
    [P_FILLET] = {"fillet", HZE_ENUM, "", 0, 0, 0, 0, "sainsot|none", "fillet-foundation compliance", NULL, 0},
    [P_THETAF] = {"root_angle", HZE_ENUM, "", 0, 0, 0, 0, "generated|straight",
                  "tooth-root half angle for the fillet: as the rack cutter generates it, or straight-line", NULL, 0},
    [P_CONSTANT] = {"constant_stiffness", HZE_BOOL, "", 0, 0, 1, 0, NULL,
                    "freeze Km at its healthy mean (energy checks)", NULL, 0},
    [P_POINTS] = {"table_points", HZE_INT, "", 64, 8, 4096, 0, NULL, "table points per mesh period", NULL, 0},
    [P_SPALLS] = {"spalls", HZE_RECORDS, "", 0, 0, 0, 0, NULL,
                  "tooth spalls: {member=, tooth=, width=, depth=, length=, start=, section=, flank=}",
                  spall_fields, S_NFIELD},
    [P_CENTRE] = {"centre_angle", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                  "direction from the pinion centre to the gear centre (default: from the bodies' "
                  "positions, else 0)", NULL, 0},
    [P_POS1] = {"pinion_position", HZE_REALS, "m", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                "pinion's nominal centre {x, y} (default: the pinion body's position)", NULL, 0},
    [P_POS2] = {"gear_position", HZE_REALS, "m", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                "gear's nominal centre {x, y} (default: the gear body's position)", NULL, 0},
    [P_CARRIER] = {"carrier", HZE_DOF, "", 0, 0, 0, HZE_MAY_BE_GROUND, NULL,
                   "rotation of the carrier that carries the centre line about the origin (planetary sets)", NULL, 0},
    [P_INTERNAL] = {"internal", HZE_BOOL, "", 0, 0, 1, 0, NULL,
                    "internal pair: the gear is a ring with z_gear internal teeth around the pinion", NULL, 0},
    [P_KCONST] = {"stiffness", HZE_REAL, "N/m", 0, 0, HUGE_VAL, HZE_MIN_EXCLUSIVE, NULL,
                  "constant mesh stiffness instead of the potential-energy table (linear models)", NULL, 0},
    [P_RB1] = {"base_radius_pinion", HZE_REAL, "m", 0, 0, 10, HZE_MIN_EXCLUSIVE, NULL,
               "pinion base radius for the kinematics, with `stiffness` (default m z cos a0 / 2)", NULL, 0},
    [P_RB2] = {"base_radius_gear", HZE_REAL, "m", 0, 0, 10, HZE_MIN_EXCLUSIVE, NULL,
               "gear base radius for the kinematics, with `stiffness`", NULL, 0},
    [P_FLANK] = {"loaded_flank", HZE_ENUM, "", 2, 0, 0, 0, "ccw|cw|auto",
                 "without backlash, the faces in contact: auto (whichever the transmitted torque "
                 "loads: the more compressed, no free play), or only ccw (loaded when the driver "
                 "turns counter-clockwise) or only cw; a `linear` mesh: ccw unless named", NULL, 0},
    [P_LINEAR] = {"linear", HZE_BOOL, "", 0, 0, 1, 0, NULL,
                  "two-sided linear spring on the loaded_flank's line of action (no contact loss): "
                  "linear models, with a constant `stiffness`", NULL, 0},
    [P_PHASE] = {"pinion_phase", HZE_REAL, "rad", 0, -HUGE_VAL, HUGE_VAL, 0, NULL,
                 "pinion rotation (relative to the carrier) at which its tooth 1 enters this mesh: "
                 "the planet angle for a sun's meshes, so tooth numbers and mesh phases agree", NULL, 0},
};

typedef struct spall_on {
  int member, tooth; /* 0 pinion / 1 gear, 0-based tooth */
  int flank;         /* 0 ccw faces, 1 cw faces */
  hzg_spall sp;
} spall_on;

typedef struct mesh {
  int xp, yp, tp, xg, yg, tg; /* local DOFs */
  int tc;                     /* carrier rotation, -1 without (fixed centre line) */
  double sa, ca, rbp, rbg;
  double cm, backlash;
  int clip, lagrange, constant, internal;
  int flank_mode;             /* without backlash: 0 ccw faces only, 1 cw only, 2 auto */
  int linear;                 /* two-sided linear spring on one flank's line */
  double phase;               /* table origin: pinion angle at which its tooth 1 enters */
  /* physics.md 2.6: flank f (0: ccw faces, 1: cw faces) has the line of action nf[f] at carrier
   * angle 0 and delta_f = (qp - qg) . nf + cr[f][0] thp + cr[f][1] thg (+ carrier terms) */
  double nf[2][2], cr[2][2];
  double d0[2];        /* nominal pinion centre minus gear centre (carrier formulation) */
  double c0[2];        /* -d0 . nf[f] */
  double phase2;       /* the cw flank reads the table at phase2 - (thp - thc) */
  int warn_slot;       /* ev->work index of the carried-load flag */
  int nloc;            /* local DOFs bound */
  hzg_tooth t[2];
  double eps;          /* contact ratio */
  double period;       /* 2 pi / Z1 */
  int nper, nperiod, n, npair;
  double* angle;       /* (n) */
  double* k;           /* (n + 1) total, closed */
  double* dk;          /* (n + 1) node slopes per table step, monotone (Fritsch-Carlson) */
  int* pairs;          /* (n) */
  double* kpair;       /* (n x npair) */
  /* the cw flank's table: the same arrays unless a spall sits on a cw face */
  double *k2, *dk2, *kpair2;
  int* pairs2;
  double k_mean, k_min, k_max;
  int nspall;
  spall_on spall[MAX_SPALLS];
} mesh;

/* ---- tooth geometry and compliances (physics.md 2.1-2.4) -------------------------------- */

static void tooth_geometry(hzg_tooth* t, int z, double m, double a0, double ha, double cc,
                           double rint, int straight_root) {
  t->z = z;
  t->r = 0.5 * m * z;
  t->rb = t->r * cos(a0);
  t->ra = t->r + ha * m;
  t->rf = t->r - (ha + cc) * m;
  t->rint = rint;
  t->alpha2 = M_PI / (2.0 * z) + tan(a0) - a0;
  t->hf = t->rf / rint;
  if (!straight_root) { /* the root as the rack cutter generates it (Ma et al. 2014) */
    double rho = cc / (1 - sin(a0));
    t->thetaf = (M_PI / 2 + 2 * tan(a0) * (ha - rho) + 2 * rho / cos(a0)) / z;
  } else if (t->rb >= t->rf) {
    t->thetaf = asin(t->rb * sin(t->alpha2) / t->rf); /* alpha3 */
  } else {
    double tau = sqrt(pow(t->rf / t->rb, 2) - 1); /* involute half angle at the root circle */
    t->thetaf = t->alpha2 - (tau - atan(tau));
  }
}

/* section reduction by a spall: factors multiplying the healthy bending (1/I) and shear/axial
 * (1/A) integrands at a section of half thickness hx; 0 if outside the spall */
static int spall_factors(const hzg_spall* s, double W, double hx, double* fb, double* fa) {
  double A0 = 2 * hx * W, I0 = 2.0 / 3.0 * W * hx * hx * hx;
  double A = A0 - s->ws * s->h;
  if (A <= 0) return -1;
  double I;
  if (s->exact) {
    double d = hx - 0.5 * s->h;
    I = I0 - s->ws * pow(s->h, 3) / 12 - s->ws * s->h * d * d - pow(s->ws * s->h * d, 2) / A;
  } else {
    I = I0 - s->ws * pow(s->h, 3) / 12;
  }
  if (I <= 0) return -1;
  *fb = I0 / I;
  *fa = A0 / A;
  return 0;
}

/* 4-point Gauss-Legendre on [a, b] in `panels` panels of the three profile integrands */
static const double GX[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                             0.8611363115940526};
static const double GW[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                             0.3478548451374538};

static int profile_integrals(const hzg_tooth* t, double a1, double lo, double hi, double E,
                             double nu, double W, const hzg_spall* sp, double out[3]) {
  const double a2 = t->alpha2, ca1 = cos(a1), sa1 = sin(a1);
  const int panels = 48;
  double h = (hi - lo) / panels;
  for (int p = 0; p < panels; p++)
    for (int g = 0; g < 4; g++) {
      double a = lo + h * (p + 0.5 + 0.5 * GX[g]), w = 0.5 * h * GW[g];
      double S = sin(a) + (a2 - a) * cos(a), base = (a2 - a) * cos(a);
      double fb = 1, fa = 1;
      if (sp) {
        double tau = a2 - a, s_arc = 0.5 * t->rb * tau * tau;
        if (s_arc >= sp->s0 && s_arc <= sp->s1 &&
            spall_factors(sp, W, t->rb * S, &fb, &fa))
          return -1;
      }
      double m = 1 + ca1 * ((a2 - a) * sin(a) - cos(a));
      out[0] += w * fb * 3 * m * m * base / (2 * E * W * S * S * S);
      out[1] += w * fa * 1.2 * (1 + nu) * base * ca1 * ca1 / (E * W * S);
      out[2] += w * fa * base * sa1 * sa1 / (2 * E * W * S);
    }
  return 0;
}

int hzg_tooth_compliance(const hzg_tooth* t, double a1, double E, double nu, double W,
                        const hzg_spall* sp, int fillet, hzg_compliance* out) {
  memset(out, 0, sizeof *out);
  const double a2 = t->alpha2;
  double up = a2;
  if (t->rf > t->rb) up = a2 - sqrt(pow(t->rf / t->rb, 2) - 1); /* alpha5 (2.3) */
  /* split the integral at the spall's edges, where the integrand jumps */
  double cuts[4] = {-a1, up, up, up};
  int nc = 2;
  if (sp) {
    for (int e = 0; e < 2; e++) {
      double s = e ? sp->s1 : sp->s0, a = a2 - sqrt(2 * fmax(s, 0) / t->rb);
      if (a > -a1 && a < up) cuts[nc++] = a;
    }
    for (int i = 1; i < nc; i++) /* sort */
      for (int j = i; j > 0 && cuts[j] < cuts[j - 1]; j--) {
        double x = cuts[j];
        cuts[j] = cuts[j - 1];
        cuts[j - 1] = x;
      }
  }
  double acc[3] = {0, 0, 0};
  for (int i = 0; i + 1 < nc; i++)
    if (profile_integrals(t, a1, cuts[i], cuts[i + 1], E, nu, W, sp, acc)) return -1;
  out->bending = acc[0];
  out->shear = acc[1];
  out->axial = acc[2];
  if (t->rb >= t->rf) { /* the straight part below the base circle, closed form (2.3) */
    double ca1 = cos(a1), sa1 = sin(a1), sa2 = sin(a2), ca2 = cos(a2);
    double a3 = asin(t->rb * sa2 / t->rf), q = t->rf / t->rb;
    out->bending += (pow(1 - q * ca1 * cos(a3), 3) - pow(1 - ca1 * ca2, 3)) /
                    (2 * E * W * ca1 * pow(sa2, 3));
    out->shear += 1.2 * (1 + nu) * ca1 * ca1 * (ca2 - q * cos(a3)) / (E * W * sa2);
    out->axial += sa1 * sa1 * (ca2 - q * cos(a3)) / (2 * E * W * sa2);
  }
  if (fillet) { /* Sainsot, Velex & Duverger 2004 (2.4) */
    static const double C[4][6] = {
        {-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045},
        {60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086},
        {-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236},
        {-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904}};
    double X[4], th = t->thetaf, hf = t->hf;
    for (int i = 0; i < 4; i++)
      X[i] = C[i][0] / (th * th) + C[i][1] * hf * hf + C[i][2] * hf / th + C[i][3] / th +
             C[i][4] * hf + C[i][5];
    double uf = t->rb / cos(a1) - t->rf, Sf = 2 * t->rf * th, ta = tan(a1);
    out->fillet = cos(a1) * cos(a1) / (E * W) *
                  (X[0] * pow(uf / Sf, 2) + X[1] * (uf / Sf) + X[2] * (1 + X[3] * ta * ta));
  }
  return 0;
}

/* Ring (internal) tooth, physics.md 13.4: a cantilever along its radial centre line from the contact
 * at radius rc out to the root circle.  At radius r its half angle is psi(r) = pi/2Z - inv a0 +
 * inv a(r) (tooth and space of an external gear swapped), centre-line abscissa x = r cos psi and
 * half thickness h = r sin psi; the load makes a1 = a(rc) + psi(rc) with the normal to the centre
 * line and pushes toward the root.  M(x) = cos a1 (x - xc) - sin a1 hc;
 * 1/kb = int M^2 / (E I), 1/ks = int 1.2 (1 + nu) cos^2 a1 / (E W h), 1/ka = int sin^2 a1 / (2 E W h),
 * with I = 2/3 W h^3 (the energy method of 2.2 in radial form, as Chen & Shao for internal teeth).
 * Gauss-Legendre in r, split at a spall's edges.  No foundation (rim) term. */
static double ring_psi(const hzg_tooth* t, double r) {
  double a0 = acos(t->rb / t->r), ar = acos(t->rb / r);
  return M_PI / (2.0 * t->z) - (tan(a0) - a0) + (tan(ar) - ar);
}

int hzg_ring_tooth_compliance(const hzg_tooth* t, double rc, double E, double nu, double W,
                             const hzg_spall* sp, hzg_compliance* out) {
  memset(out, 0, sizeof *out);
  const double rb = t->rb, psic = ring_psi(t, rc);
  const double a1 = acos(rb / rc) + psic, ca1 = cos(a1), sa1 = sin(a1);
  const double xc = rc * cos(psic), hc = rc * sin(psic);
  double cuts[4] = {rc, t->rf, t->rf, t->rf};
  int nc = 2;
  if (sp)
    for (int e = 0; e < 2; e++) {
      double r = sqrt(rb * rb + 2 * rb * fmax(e ? sp->s1 : sp->s0, 0));
      if (r > rc && r < t->rf) cuts[nc++] = r;
    }
  for (int i = 1; i < nc; i++)
    for (int j = i; j > 0 && cuts[j] < cuts[j - 1]; j--) {
      double x = cuts[j];
      cuts[j] = cuts[j - 1];
      cuts[j - 1] = x;
    }
  const int panels = 48;
  for (int c = 0; c + 1 < nc; c++) {
    double lo = cuts[c], hi = cuts[c + 1], hp = (hi - lo) / panels;
    for (int p = 0; p < panels; p++)
      for (int g = 0; g < 4; g++) {
        double r = lo + hp * (p + 0.5 + 0.5 * GX[g]), w = 0.5 * hp * GW[g];
        double psi = ring_psi(t, r), dpsi = sqrt(r * r - rb * rb) / (rb * r);
        double x = r * cos(psi), h = r * sin(psi), dx = cos(psi) - r * sin(psi) * dpsi;
        double fb = 1, fa = 1;
        if (sp) {
          double s_arc = (r * r - rb * rb) / (2 * rb);
          if (s_arc >= sp->s0 && s_arc <= sp->s1 && spall_factors(sp, W, h, &fb, &fa)) return -1;
        }
        double M = ca1 * (x - xc) - sa1 * hc;
        out->bending += w * dx * fb * M * M / (E * (2.0 / 3.0) * W * h * h * h);
        out->shear += w * dx * fa * 1.2 * (1 + nu) * ca1 * ca1 / (E * W * h);
        out->axial += w * dx * fa * sa1 * sa1 / (2 * E * W * h);
      }
  }
  return 0;
}

static double total(const hzg_compliance* c) { return c->bending + c->shear + c->axial + c->fillet; }

/* ---- the table -------------------------------------------------------------------------- */

typedef struct mesh_setup {
  double E, nu, W, a0;
  int fillet;
  double tan_start, tan_a2; /* physics.md 2.5 */
  double a_sin;             /* internal pairs: a sin a0, the ring's roll ahead of the pinion's */
} mesh_setup;

/* stiffness of one pair at theta1 (pinion rotation since it entered contact) */
static double pair_stiffness(const mesh* s, const mesh_setup* u, double th1, const hzg_spall* sp_p,
                             const hzg_spall* sp_g, int* fail) {
  const hzg_tooth *p = &s->t[0], *g = &s->t[1];
  double a1p = th1 + u->tan_start - p->alpha2;
  double a1g = u->tan_a2 - g->alpha2 - ((double)p->z / g->z) * th1;
  if (s->internal) { /* the ring's roll distance runs a sin a0 ahead of the pinion's (9.4) */
    double s2 = (th1 + u->tan_start) * p->rb + u->a_sin, rc = sqrt(g->rb * g->rb + s2 * s2);
    double weff = u->W;
    if (sp_p) {
      double tau = a1p + p->alpha2, sc = 0.5 * p->rb * tau * tau;
      if (sc >= sp_p->s0 && sc <= sp_p->s1) weff = fmin(weff, u->W - sp_p->ws);
    }
    if (sp_g) {
      double sc = 0.5 * s2 * s2 / g->rb;
      if (sc >= sp_g->s0 && sc <= sp_g->s1) weff = fmin(weff, u->W - sp_g->ws);
    }
    if (weff <= 0) return 0.0;
    hzg_compliance cp, cg;
    if (hzg_tooth_compliance(p, a1p, u->E, u->nu, u->W, sp_p, u->fillet, &cp) ||
        hzg_ring_tooth_compliance(g, rc, u->E, u->nu, u->W, sp_g, &cg)) {
      *fail = 1;
      return 0.0;
    }
    double kh = M_PI * u->E * weff / (4 * (1 - u->nu * u->nu));
    return 1.0 / (1.0 / kh + total(&cp) + total(&cg));
  }
  double W = u->W, weff = W;
  /* the contact point on a spalled tooth: Hertz over the remaining width */
  const hzg_spall* sps[2] = {sp_p, sp_g};
  double a1s[2] = {a1p, a1g};
  const hzg_tooth* ts[2] = {p, g};
  for (int i = 0; i < 2; i++) {
    if (!sps[i]) continue;
    double tau = a1s[i] + ts[i]->alpha2, sc = 0.5 * ts[i]->rb * tau * tau;
    if (sc >= sps[i]->s0 && sc <= sps[i]->s1) weff = fmin(weff, W - sps[i]->ws);
  }
  if (weff <= 0) return 0.0; /* a full-width spall: the pair carries nothing here */
  hzg_compliance cp, cg;
  if (hzg_tooth_compliance(p, a1p, u->E, u->nu, W, sp_p, u->fillet, &cp) ||
      hzg_tooth_compliance(g, a1g, u->E, u->nu, W, sp_g, u->fillet, &cg)) {
    *fail = 1;
    return 0.0;
  }
  double kh = M_PI * u->E * weff / (4 * (1 - u->nu * u->nu));
  return 1.0 / (1.0 / kh + total(&cp) + total(&cg));
}

static long gcd(long a, long b) { return b ? gcd(b, a % b) : a; }

/* One flank's table over the whole span.  Table period n holds the pair that entered contact n
 * mesh periods after the origin.  ccw faces (physics.md 2.5): pinion tooth n with gear tooth n.
 * cw faces, read at phase2 - thp (2.6): the mirror image, pinion tooth -n with gear tooth 1 - n. */
static void fill_flank(mesh* s, const mesh_setup* u, int flank, const double* healthy, double* k,
                       int* pairs, double* kpair, int* fail) {
  int z1 = s->t[0].z, z2 = s->t[1].z;
  const double dth = s->period / s->nper, len = s->eps * s->period;
  for (int i = 0; i < s->n; i++) {
    int period = i / s->nper, r = i % s->nper;
    for (int j = 0; j < s->npair; j++) {
      double th1 = r * dth + j * s->period;
      if (th1 > len) continue;
      long n = period - j; /* the mesh period in which this pair entered */
      long np = flank ? -n : n, ng = flank ? 1 - n : n;
      int tp = (int)(((np % z1) + z1) % z1), tg = (int)(((ng % z2) + z2) % z2);
      const hzg_spall *sp_p = NULL, *sp_g = NULL;
      for (int q = 0; q < s->nspall; q++) {
        if (s->spall[q].flank != flank) continue;
        if (s->spall[q].member == 0 && s->spall[q].tooth == tp) sp_p = &s->spall[q].sp;
        if (s->spall[q].member == 1 && s->spall[q].tooth == tg) sp_g = &s->spall[q].sp;
      }
      double kp = (sp_p || sp_g) ? pair_stiffness(s, u, th1, sp_p, sp_g, fail)
                                 : healthy[r * s->npair + j];
      kpair[i * s->npair + j] = kp;
      k[i] += kp;
      pairs[i] += kp > 0;
    }
    s->k_min = fmin(s->k_min, k[i]);
    s->k_max = fmax(s->k_max, k[i]);
  }
  k[s->n] = k[0];
}

/* Monotone cubic Hermite slopes (Fritsch & Carlson 1980): the interpolant is C1 and does not
 * overshoot at the jumps where pairs enter and leave contact.  A piecewise-linear table has a
 * corner there, and every corner restarts the BDF integrator at order 1: C1 cuts the steps of
 * a run several times over. */
static void slopes(const mesh* s, const double* k, double* dk) {
  for (int i = 0; i <= s->n; i++) {
    int ip = i == 0 ? s->n - 1 : i - 1, in = i == s->n ? 1 : i + 1;
    double left = k[i] - k[ip], right = k[in] - k[i];
    if (left * right <= 0) dk[i] = 0.0; /* extremum or flat: no overshoot */
    else dk[i] = 2.0 / (1.0 / left + 1.0 / right); /* harmonic mean */
  }
}

static int build_table(hze_build* b, mesh* s, const mesh_setup* u) {
  int z1 = s->t[0].z, z2 = s->t[1].z, gear_fault = 0, cw_fault = 0;
  for (int i = 0; i < s->nspall; i++) {
    gear_fault |= s->spall[i].member == 1;
    cw_fault |= s->spall[i].flank == 1;
  }
  s->npair = (int)ceil(s->eps - 1e-12);
  if (s->npair > MAX_PAIRS) return hze_fail(b, P_Z1, "contact ratio %.3f needs more than %d pairs", s->eps, MAX_PAIRS);
  /* a gear spall repeats after lcm(z1, z2) pinion teeth: the table size is checked in double
   * before any int product (coprime tooth counts make it z1 * z2 * points) */
  double lcm = gear_fault ? (double)(z1 / gcd(z1, z2)) * (double)z2 : (double)z1;
  double entries = lcm * (double)s->nper * (double)s->npair;
  if (!(entries <= 20000000.0))
    return hze_fail(b, P_POINTS, "the stiffness table would have %.4g entries (%.0f teeth x %d points x %d pairs; at most 2e7)",
                    entries, lcm, s->nper, s->npair);
  s->nperiod = (int)lcm;
  s->n = s->nperiod * s->nper;
  /* the tables stay for the runs: counted against the model's memory budget */
  size_t n = (size_t)s->n, np = (size_t)s->npair;
  s->angle = hze_alloc(b, n, sizeof *s->angle);
  s->k = hze_alloc(b, n + 1, sizeof *s->k);
  s->dk = hze_alloc(b, n + 1, sizeof *s->dk);
  s->pairs = hze_alloc(b, n, sizeof *s->pairs);
  s->kpair = hze_alloc(b, n * np, sizeof *s->kpair);
  if (cw_fault) {
    s->k2 = hze_alloc(b, n + 1, sizeof *s->k2);
    s->dk2 = hze_alloc(b, n + 1, sizeof *s->dk2);
    s->pairs2 = hze_alloc(b, n, sizeof *s->pairs2);
    s->kpair2 = hze_alloc(b, n * np, sizeof *s->kpair2);
  }
  if (!s->angle || !s->k || !s->dk || !s->pairs || !s->kpair ||
      (cw_fault && (!s->k2 || !s->dk2 || !s->pairs2 || !s->kpair2)))
    return 1; /* hze_alloc said why */
  double* healthy = calloc((size_t)s->nper * np, sizeof *healthy);
  if (!healthy) return hze_fail(b, -1, "out of memory for the stiffness table");
  const double dth = s->period / s->nper, len = s->eps * s->period;
  int fail = 0;
  for (int i = 0; i < s->nper; i++)
    for (int j = 0; j < s->npair; j++) {
      double th1 = i * dth + j * s->period;
      healthy[i * s->npair + j] = th1 <= len ? pair_stiffness(s, u, th1, NULL, NULL, &fail) : 0.0;
    }
  double sum = 0;
  s->k_min = HUGE_VAL;
  s->k_max = 0;
  for (int i = 0; i < s->n; i++) s->angle[i] = i * dth;
  fill_flank(s, u, 0, healthy, s->k, s->pairs, s->kpair, &fail);
  slopes(s, s->k, s->dk);
  if (cw_fault) {
    fill_flank(s, u, 1, healthy, s->k2, s->pairs2, s->kpair2, &fail);
    slopes(s, s->k2, s->dk2);
  }
  /* the healthy mean over one mesh period sets the damping: a fault does not change Cm */
  for (int r = 0; r < s->nper; r++)
    for (int j = 0; j < s->npair; j++) sum += healthy[r * s->npair + j];
  s->k_mean = sum / s->nper;
  free(healthy);
  if (fail) return hze_fail(b, P_SPALLS, "the spall leaves no material in a section of the tooth (too deep)");
  return 0;
}

/* ---- declare ------------------------------------------------------------------------------ */

static double contact_ratio(const hzg_tooth* p, const hzg_tooth* g, double a0, double m) {
  double a = 0.5 * m * (p->z + g->z);
  return (sqrt(p->ra * p->ra - p->rb * p->rb) + sqrt(g->ra * g->ra - g->rb * g->rb) - a * sin(a0)) /
         (M_PI * m * cos(a0));
}

/* Internal pair (physics.md 13.4): the ring's tip circle lies inside its pitch circle, r2 - ha m,
 * and the path of contact runs from where it cuts the line of action to the pinion's tip. */
static double contact_ratio_internal(const hzg_tooth* p, int z2, double a0, double m, double ha) {
  double r2 = 0.5 * m * z2, rb2 = r2 * cos(a0), ra2 = r2 - ha * m, a = 0.5 * m * (z2 - p->z);
  return (sqrt(p->ra * p->ra - p->rb * p->rb) - sqrt(ra2 * ra2 - rb2 * rb2) + a * sin(a0)) /
         (M_PI * m * cos(a0));
}

static int check(hze_build* b) {
  double a0 = hze_real(b, P_ALPHA), ha = hze_real(b, P_HA);
  double zmin = 2 * ha / (sin(a0) * sin(a0)); /* below it the cutter undercuts the root */
  int internal = hze_bool(b, P_INTERNAL), table = !hze_is_set(b, P_KCONST);
  if (table && !hze_is_set(b, P_WIDTH))
    return hze_fail(b, P_WIDTH, "is required (the face width, for the mesh stiffness)");
  if ((hze_is_set(b, P_RB1) || hze_is_set(b, P_RB2)) && table)
    return hze_fail(b, hze_is_set(b, P_RB1) ? P_RB1 : P_RB2,
                    "is only for a constant `stiffness` (the table needs the involute geometry)");
  for (int i = 0; i < 2; i++) {
    int z = hze_int(b, i ? P_Z2 : P_Z1);
    if (i && internal) {
      if (z <= hze_int(b, P_Z1))
        return hze_fail(b, P_Z2, "a ring needs more teeth (%d) than its pinion (%d)", z, hze_int(b, P_Z1));
      continue;
    }
    /* undercut changes the tooth's root, which only the stiffness table reads: with a constant
     * `stiffness` the count is bookkeeping (the mesh frequency) */
    if (table && z < zmin)
      return hze_fail(b, i ? P_Z2 : P_Z1, "%d teeth are below the undercut limit %.1f for a %.1f deg pressure angle",
                      z, zmin, a0 * 180 / M_PI);
    if (!table) continue;
    if (!hze_is_set(b, i ? P_BORE2 : P_BORE1))
      return hze_fail(b, i ? P_BORE2 : P_BORE1, "is required (the hub radius, for the fillet foundation)");
    double m = hze_real(b, P_MODULE);
    double rf = 0.5 * m * z - (ha + hze_real(b, P_CC)) * m;
    double bore = hze_real(b, i ? P_BORE2 : P_BORE1);
    if (bore >= rf)
      return hze_fail(b, i ? P_BORE2 : P_BORE1, "bore radius %g m is not inside the root radius %g m", bore, rf);
  }
  for (int i = 0; i < 2; i++) {
    int n = 0;
    hze_reals(b, i ? P_POS2 : P_POS1, &n);
    if (hze_is_set(b, i ? P_POS2 : P_POS1) && n != 2)
      return hze_fail(b, i ? P_POS2 : P_POS1, "must be {x, y} (m), got %d numbers", n);
  }
  return 0;
}

/* The centre line (physics.md 2.6): its direction beta from pinion to gear, and the nominal
 * pinion-minus-gear centre offset d0 (needed when a carrier turns the line). */
static int centre_line(hze_build* b, mesh* s, double a) {
  int n1 = 0, n2 = 0;
  const double* p1 = hze_is_set(b, P_POS1) ? hze_reals(b, P_POS1, &n1) : NULL;
  const double* p2 = hze_is_set(b, P_POS2) ? hze_reals(b, P_POS2, &n2) : NULL;
  double beta = 0.0;
  if (p1 && p2) {
    double dx = p2[0] - p1[0], dy = p2[1] - p1[1], dist = hypot(dx, dy);
    if (!(dist > 0))
      return hze_fail(b, P_POS2, "the pinion and gear positions coincide: no centre line");
    beta = atan2(dy, dx);
    if (fabs(dist - a) > 0.01 * a)
      hze_warn(b, P_POS2, "the bodies are %.6g m apart, the %s pair's centre distance is %.6g m",
               dist, s->internal ? "internal" : "external", a);
    if (hze_is_set(b, P_CENTRE) && fabs(remainder(hze_real(b, P_CENTRE) - beta, 2 * M_PI)) > 1e-9)
      return hze_fail(b, P_CENTRE, "%.6g rad disagrees with the bodies' positions (%.6g rad)",
                      hze_real(b, P_CENTRE), beta);
    s->d0[0] = p1[0] - p2[0];
    s->d0[1] = p1[1] - p2[1];
  } else {
    if (p1 || p2)
      hze_warn(b, p1 ? P_POS1 : P_POS2, "only one of the two bodies has a position: the centre line "
               "comes from centre_angle (default 0)");
    if (hze_is_set(b, P_CENTRE)) beta = hze_real(b, P_CENTRE);
    s->d0[0] = -a * cos(beta);
    s->d0[1] = -a * sin(beta);
  }
  /* flank 0 (ccw faces): n = sigma (sin a0 e + cos a0 t); flank 1 (cw faces): its mirror image
   * about the centre line.  e = (cos beta, sin beta), t = (-sin beta, cos beta). */
  double sig = s->internal ? -1.0 : 1.0;
  double cb = beta == 0.0 ? 1.0 : cos(beta), sb = beta == 0.0 ? 0.0 : sin(beta);
  s->nf[0][0] = sig * (s->sa * cb - s->ca * sb);
  s->nf[0][1] = sig * (s->sa * sb + s->ca * cb);
  s->nf[1][0] = sig * (s->sa * cb + s->ca * sb);
  s->nf[1][1] = sig * (s->sa * sb - s->ca * cb);
  s->cr[0][0] = s->rbp;
  s->cr[0][1] = sig * s->rbg;
  s->cr[1][0] = -s->rbp;
  s->cr[1][1] = -sig * s->rbg;
  for (int f = 0; f < 2; f++) s->c0[f] = -(s->d0[0] * s->nf[f][0] + s->d0[1] * s->nf[f][1]);
  return 0;
}

static int declare(hze_build* b, void** impl) {
  mesh* s = calloc(1, sizeof *s);
  if (!s) return hze_fail(b, -1, "out of memory");
  *impl = s;
  s->xp = hze_bind_dof(b, P_PINION, "x", HZE_FORCED);
  s->yp = hze_bind_dof(b, P_PINION, "y", HZE_FORCED);
  s->tp = hze_bind_dof(b, P_PINION, "theta", HZE_FORCED);
  s->xg = hze_bind_dof(b, P_GEAR, "x", HZE_FORCED);
  s->yg = hze_bind_dof(b, P_GEAR, "y", HZE_FORCED);
  s->tg = hze_bind_dof(b, P_GEAR, "theta", HZE_FORCED);
  if (s->xp < 0 || s->yp < 0 || s->tp < 0 || s->xg < 0 || s->yg < 0 || s->tg < 0) return 1;
  s->tc = hze_bind_dof(b, P_CARRIER, NULL, HZE_FORCED);
  if (s->tc == -2) return 1;
  if (s->tc >= 0 && hze_dof_kind_of(b, s->tc) != HZE_ANGLE)
    return hze_fail(b, P_CARRIER, "must be a rotation");
  if (s->tc >= 0 && (!hze_is_set(b, P_POS1) || !hze_is_set(b, P_POS2)))
    return hze_fail(b, P_CARRIER, "a carried mesh needs both bodies' positions (body{position = {x, y}})");
  s->tc = s->tc >= 0 ? s->tc : -1;
  s->nloc = 1 + (s->tc > s->tg ? s->tc : s->tg);
  double m = hze_real(b, P_MODULE), a0 = hze_real(b, P_ALPHA);
  double ha = hze_real(b, P_HA), cc = hze_real(b, P_CC);
  int straight = hze_enum(b, P_THETAF) == 1;
  s->internal = hze_bool(b, P_INTERNAL);
  int table = !hze_is_set(b, P_KCONST);
  double bore1 = hze_is_set(b, P_BORE1) ? hze_real(b, P_BORE1) : 0.25 * m * hze_int(b, P_Z1);
  double bore2 = hze_is_set(b, P_BORE2) ? hze_real(b, P_BORE2) : 0.25 * m * hze_int(b, P_Z2);
  tooth_geometry(&s->t[0], hze_int(b, P_Z1), m, a0, ha, cc, bore1, straight);
  tooth_geometry(&s->t[1], hze_int(b, P_Z2), m, a0, ha, cc, bore2, straight);
  if (s->internal) { /* a ring: tip inside, root outside its pitch circle (9.4) */
    s->t[1].ra = s->t[1].r - ha * m;
    s->t[1].rf = s->t[1].r + (ha + cc) * m;
    if (!(s->t[1].ra > s->t[1].rb))
      return hze_fail(b, P_Z2, "the ring's tip circle (%.4g m) is inside its base circle (%.4g m): no involute there",
                      s->t[1].ra, s->t[1].rb);
  }
  s->eps = s->internal ? contact_ratio_internal(&s->t[0], s->t[1].z, a0, m, ha)
                       : contact_ratio(&s->t[0], &s->t[1], a0, m);
  if (!(s->eps >= 1.0))
    return hze_fail(b, P_HA, "contact ratio %.3f is below 1: the teeth cannot mesh continuously", s->eps);
  for (int i = 0; table && i < 2 - s->internal; i++) {
    const hzg_tooth* t = &s->t[i];
    /* the fit's range, theta_f widened from 0.12 to 0.125 where it stays smooth (physics.md 2.4) */
    if (t->hf < 1.4 || t->hf > 7 || t->thetaf < 0.01 || t->thetaf > 0.125)
      hze_warn(b, i ? P_BORE2 : P_BORE1,
               "%s: hf = %.3g, theta_f = %.4g outside the range of the Sainsot fit (1.4-7, 0.01-0.125)",
               i ? "gear" : "pinion", t->hf, t->thetaf);
  }
  s->sa = sin(a0);
  s->ca = cos(a0);
  s->rbp = hze_is_set(b, P_RB1) ? hze_real(b, P_RB1) : s->t[0].rb;
  s->rbg = hze_is_set(b, P_RB2) ? hze_real(b, P_RB2) : s->t[1].rb;
  s->period = 2 * M_PI / s->t[0].z;
  s->nper = hze_int(b, P_POINTS);
  s->backlash = hze_real(b, P_BACKLASH);
  s->clip = hze_bool(b, P_CLIP);
  s->lagrange = hze_bool(b, P_LAGRANGE);
  s->constant = hze_bool(b, P_CONSTANT) || !table;
  s->linear = hze_bool(b, P_LINEAR);
  /* without backlash the loaded faces follow the windup (auto) unless named; a linear spring
   * works on one line of action, the ccw faces' unless named */
  s->flank_mode = hze_enum(b, P_FLANK);
  if (s->linear && !hze_is_set(b, P_FLANK)) s->flank_mode = 0;
  s->phase = hze_real(b, P_PHASE);
  if (s->linear && (table || isfinite(s->backlash) || s->flank_mode == 2))
    return hze_fail(b, P_LINEAR, "needs a constant `stiffness`, no backlash and loaded_flank ccw or cw");
  if (hze_is_set(b, P_FLANK) && isfinite(s->backlash))
    return hze_fail(b, P_FLANK, "is for one-sided contact: with `backlash` both flanks work");
  double a_kin = s->internal ? (s->rbg - s->rbp) / s->ca : (s->rbg + s->rbp) / s->ca;
  if (centre_line(b, s, a_kin)) return 1;
  mesh_setup u = {hze_real(b, P_E), hze_real(b, P_NU), hze_real(b, P_WIDTH), a0,
                  hze_enum(b, P_FILLET) == 0, 0, 0, 0};
  const hzg_tooth *p = &s->t[0], *g = &s->t[1];
  double a = 0.5 * m * (p->z + g->z);
  u.tan_start = (a * sin(a0) - sqrt(g->ra * g->ra - g->rb * g->rb)) / p->rb;
  u.tan_a2 = sqrt(g->ra * g->ra - g->rb * g->rb) / g->rb;
  if (s->internal) { /* entry where the ring's tip circle cuts the line of action (9.4) */
    double ai = 0.5 * m * (g->z - p->z);
    u.a_sin = ai * sin(a0);
    u.tan_start = (sqrt(g->ra * g->ra - g->rb * g->rb) - u.a_sin) / p->rb;
  }
  /* the cw faces reach the pitch point half a mesh period after the ccw faces of the same tooth,
   * and run the mirror image of the ccw table: k_cw(thp) = k_ccw(2 th_pitch + period/2 - thp) */
  s->phase2 = 2 * (tan(a0) - u.tan_start) + 0.5 * s->period;
  int n;
  const double* sp = hze_records(b, P_SPALLS, &n);
  if (n > MAX_SPALLS) return hze_fail(b, P_SPALLS, "at most %d spalls", MAX_SPALLS);
  if (n && !table) return hze_fail(b, P_SPALLS, "need the stiffness table: not with a constant `stiffness`");
  for (int i = 0; i < n; i++) {
    const double* r = sp + i * S_NFIELD;
    spall_on* o = &s->spall[s->nspall++];
    o->member = (int)r[S_MEMBER];
    o->tooth = (int)r[S_TOOTH] - 1;
    o->flank = (int)r[S_FLANK];
    const hzg_tooth* t = &s->t[o->member];
    if (o->tooth >= t->z)
      return hze_fail(b, P_SPALLS, "spall %d: tooth %d, but the %s has %d teeth", i + 1, o->tooth + 1,
                      o->member ? "gear" : "pinion", t->z);
    double tau_tip = sqrt(t->ra * t->ra / (t->rb * t->rb) - 1);
    double s_tip = 0.5 * t->rb * tau_tip * tau_tip, tau_p = tan(a0);
    double s_root = t->rf > t->rb ? 0.5 * t->rb * (pow(t->rf / t->rb, 2) - 1) : 0.0;
    int ring = s->internal && o->member == 1;
    if (ring) { /* the ring's involute runs from its tip (inside) out to its root */
      double x = s_tip;
      s_tip = s_root;
      s_root = x;
    }
    o->sp.ws = r[S_WIDTH];
    o->sp.h = r[S_DEPTH];
    o->sp.exact = r[S_SECTION] == 0;
    o->sp.s0 = r[S_START] >= 0 ? r[S_START] : 0.5 * t->rb * tau_p * tau_p - 0.5 * r[S_LENGTH];
    o->sp.s1 = o->sp.s0 + r[S_LENGTH];
    if (o->sp.ws > u.W * (1 + 1e-12))
      return hze_fail(b, P_SPALLS, "spall %d: width %g m exceeds the mesh width %g m", i + 1, o->sp.ws, u.W);
    if (o->sp.s0 < s_root || o->sp.s1 > s_tip)
      return hze_fail(b, P_SPALLS, "spall %d: it runs from %.4g to %.4g mm along the profile, but the tooth's "
                      "involute spans %.4g to %.4g mm: the spall is larger than the tooth", i + 1,
                      o->sp.s0 * 1e3, o->sp.s1 * 1e3, s_root * 1e3, s_tip * 1e3);
    double tau0 = sqrt(2 * o->sp.s1 / t->rb), a_sec = t->alpha2 - tau0;
    double hx_min = t->rb * (sin(a_sec) + tau0 * cos(a_sec));
    if (ring) { /* thinnest where the spall is nearest the ring's tip */
      double r0 = sqrt(t->rb * t->rb + 2 * t->rb * o->sp.s0);
      hx_min = r0 * sin(ring_psi(t, r0));
    }
    if (o->sp.h >= 2 * hx_min)
      return hze_fail(b, P_SPALLS, "spall %d: depth %g m is not less than the tooth thickness %g m there",
                      i + 1, o->sp.h, 2 * hx_min);
  }
  if (table) {
    if (build_table(b, s, &u)) return 1;
  } else {
    s->k_mean = s->k_min = s->k_max = hze_real(b, P_KCONST);
  }
  if (!s->k2) { /* no spall on a cw face: both flanks read the same table */
    s->k2 = s->k;
    s->dk2 = s->dk;
    s->pairs2 = s->pairs;
    s->kpair2 = s->kpair;
  }
  if (hze_is_set(b, P_DAMPING)) {
    s->cm = hze_real(b, P_DAMPING);
  } else {
    double ip = hze_dof_mass(b, s->tp), ig = hze_dof_mass(b, s->tg);
    double me = ip * ig / (ip * s->rbg * s->rbg + ig * s->rbp * s->rbp);
    s->cm = 2 * hze_real(b, P_ZETA) * sqrt(s->k_mean * me);
  }
  hze_output(b, "force", "N");
  hze_output(b, "stiffness", "N/m");
  hze_output(b, "deflection", "m");
  hze_output(b, "pairs", "");
  hze_output(b, "load", "N");
  hze_output(b, "flank", "");
  s->warn_slot = 0;
  hze_reserve_work(b, 1);
  return 0;
}

static void destroy(void* impl) {
  mesh* s = impl;
  if (!s) return;
  if (s->k2 != s->k) {
    free(s->k2);
    free(s->dk2);
    free(s->pairs2);
    free(s->kpair2);
  }
  free(s->angle);
  free(s->k);
  free(s->dk);
  free(s->pairs);
  free(s->kpair);
  free(s);
}

/* ---- run time --------------------------------------------------------------------------- */

/* Km and dKm/du at table angle u (the pinion's rotation, relative to the carrier), by monotone
 * cubic interpolation in the flank's table */
static double stiffness(const mesh* s, int flank, double th, double* dk, int* pairs) {
  if (s->constant) {
    *dk = 0;
    if (pairs) *pairs = 0;
    return s->k_mean;
  }
  const double* K = flank ? s->k2 : s->k;
  const double* D = flank ? s->dk2 : s->dk;
  double span = s->period * s->nperiod;
  double u = fmod(th, span);
  if (u < 0) u += span;
  double x = u / s->period * s->nper;
  int i = (int)x;
  if (i >= s->n) i = s->n - 1;
  double f = x - i, f2 = f * f, f3 = f2 * f;
  double y0 = K[i], y1 = K[i + 1], m0 = D[i], m1 = D[i + 1];
  double h00 = 2 * f3 - 3 * f2 + 1, h10 = f3 - 2 * f2 + f, h01 = -2 * f3 + 3 * f2, h11 = f3 - f2;
  double d = (6 * f2 - 6 * f) * (y0 - y1) + (3 * f2 - 4 * f + 1) * m0 + (3 * f2 - 2 * f) * m1;
  *dk = d * s->nper / s->period;
  if (pairs) *pairs = (flank ? s->pairs2 : s->pairs)[f < 0.5 ? i : (i + 1 < s->n ? i + 1 : 0)];
  return h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1;
}

enum { L_XP, L_YP, L_TP, L_XG, L_YG, L_TG, L_TC, NL };

typedef struct contact {
  double delta, rate, k, dk, f;
  int active;     /* +1 ccw faces, -1 cw faces, 0 none */
  int flank;      /* the flank evaluated: 0 ccw, 1 cw */
  double g[NL];   /* d delta / d q of (xp, yp, thp, xg, yg, thg, thc) */
  double dkq[NL]; /* d Km / d q */
  double n[2];    /* the flank's line of action at the carrier angle */
  double lever[2]; /* d0 + qp - qg (carrier) */
} contact;

static double at(const double* x, int i) { return i >= 0 ? x[i] : 0.0; }

/* deflection of flank f (physics.md 2.6); fills n, g and the carrier lever */
static double flank_deflection(const mesh* s, const hze_eval* ev, int f, contact* c) {
  const double* q = ev->q;
  const double* cr = s->cr[f];
  if (s->tc < 0) {
    c->n[0] = s->nf[f][0];
    c->n[1] = s->nf[f][1];
    c->g[L_TC] = 0.0;
    c->g[L_XP] = c->n[0];
    c->g[L_YP] = c->n[1];
    c->g[L_TP] = cr[0];
    c->g[L_XG] = -c->n[0];
    c->g[L_YG] = -c->n[1];
    c->g[L_TG] = cr[1];
    return (q[s->xp] - q[s->xg]) * c->n[0] + (q[s->yp] - q[s->yg]) * c->n[1] + cr[0] * q[s->tp] +
           cr[1] * q[s->tg];
  }
  /* the carrier turns the centre line: n(thc) = R(thc) nf, deflection measured from the turned
   * nominal layout, rotations relative to the carrier */
  double thc = q[s->tc], co = cos(thc), si = sin(thc);
  c->n[0] = co * s->nf[f][0] - si * s->nf[f][1];
  c->n[1] = si * s->nf[f][0] + co * s->nf[f][1];
  c->lever[0] = s->d0[0] + q[s->xp] - q[s->xg];
  c->lever[1] = s->d0[1] + q[s->yp] - q[s->yg];
  c->g[L_XP] = c->n[0];
  c->g[L_YP] = c->n[1];
  c->g[L_TP] = cr[0];
  c->g[L_XG] = -c->n[0];
  c->g[L_YG] = -c->n[1];
  c->g[L_TG] = cr[1];
  c->g[L_TC] = -c->lever[0] * c->n[1] + c->lever[1] * c->n[0] - cr[0] - cr[1];
  return c->lever[0] * c->n[0] + c->lever[1] * c->n[1] + s->c0[f] + cr[0] * (q[s->tp] - thc) +
         cr[1] * (q[s->tg] - thc);
}

static void evaluate(const mesh* s, const hze_eval* ev, contact* c) {
  const double *q = ev->q, *v = ev->v;
  double thc = at(q, s->tc);
  int f = 0;
  double d_eff;
  /* both flanks: the more compressed one touches, across the free play (auto: none) */
  double play = isfinite(s->backlash) ? s->backlash : s->flank_mode == 2 ? 0.0 : NAN;
  if (isfinite(play)) {
    contact c2;
    double d1 = flank_deflection(s, ev, 0, c);
    double d2 = flank_deflection(s, ev, 1, &c2) - play;
    if (d2 > d1) {
      *c = c2;
      f = 1;
      d_eff = d2;
    } else {
      d_eff = d1;
    }
  } else {
    f = s->flank_mode == 1;
    d_eff = flank_deflection(s, ev, f, c);
  }
  c->flank = f;
  c->delta = d_eff;
  c->rate = 0;
  const int idx[NL] = {s->xp, s->yp, s->tp, s->xg, s->yg, s->tg, s->tc};
  if (s->tc < 0) {
    c->rate = (v[s->xp] - v[s->xg]) * c->n[0] + (v[s->yp] - v[s->yg]) * c->n[1] +
              s->cr[f][0] * v[s->tp] + s->cr[f][1] * v[s->tg];
  } else {
    for (int a = 0; a < NL; a++) c->rate += c->g[a] * v[idx[a]];
  }
  double u = q[s->tp] - thc - s->phase;
  c->k = stiffness(s, f, f ? s->phase2 - u : u, &c->dk, NULL);
  if (f) c->dk = -c->dk; /* d Km / d thp */
  for (int a = 0; a < NL; a++) c->dkq[a] = 0.0;
  c->dkq[L_TP] = c->dk;
  c->dkq[L_TC] = -c->dk;
  c->f = 0;
  c->active = 0;
  if (s->linear) {
    c->f = c->k * c->delta + s->cm * c->rate;
    c->active = f ? -1 : 1;
    return;
  }
  if (c->delta > 0) {
    c->f = c->k * c->delta + s->cm * c->rate;
    c->active = (!s->clip || c->f > 0) ? (f ? -1 : 1) : 0;
  }
  if (!c->active) c->f = 0;
}

/* The flag behind the "carried no load" warning: set whenever the mesh touches, reset by the
 * first evaluation of a run (t = 0).  Diagnostic only: the forces do not read it. */
static void note_load(const mesh* s, const hze_eval* ev, int active) {
  if (!ev->work) return;
  if (ev->t == 0.0) ev->work[s->warn_slot] = 0.0;
  if (active) ev->work[s->warn_slot] = 1.0;
}

static void forces(const void* impl, const hze_eval* ev, double* f, double* g) {
  (void)g;
  const mesh* s = impl;
  contact c;
  evaluate(s, ev, &c);
  note_load(s, ev, c.active);
  const int idx[NL] = {s->xp, s->yp, s->tp, s->xg, s->yg, s->tg, s->tc};
  for (int a = 0; a < NL; a++)
    if (idx[a] >= 0) f[idx[a]] -= c.f * c.g[a];
  if (s->lagrange && c.active) {
    for (int a = 0; a < NL; a++)
      if (idx[a] >= 0 && c.dkq[a] != 0.0) f[idx[a]] -= 0.5 * c.dkq[a] * c.delta * c.delta;
  }
}

static void jacobian(const void* impl, const hze_eval* ev, hze_jac* jac) {
  const mesh* s = impl;
  contact c;
  evaluate(s, ev, &c);
  if (!c.active) return;
  const int n = s->nloc;
  const int idx[NL] = {s->xp, s->yp, s->tp, s->xg, s->yg, s->tg, s->tc};
  const double d = c.delta;
  /* with a carrier the line of action turns: d g / d thc (the geometric stiffness) */
  double H[NL][NL] = {{0}};
  double drate[NL] = {0};
  if (s->tc >= 0) {
    double np0 = -c.n[1], np1 = c.n[0]; /* dn/dthc */
    H[L_XP][L_TC] = H[L_TC][L_XP] = np0;
    H[L_YP][L_TC] = H[L_TC][L_YP] = np1;
    H[L_XG][L_TC] = H[L_TC][L_XG] = -np0;
    H[L_YG][L_TC] = H[L_TC][L_YG] = -np1;
    H[L_TC][L_TC] = -(c.lever[0] * c.n[0] + c.lever[1] * c.n[1]);
    for (int bb = 0; bb < NL; bb++)
      for (int a = 0; a < NL; a++)
        if (idx[a] >= 0) drate[bb] += H[a][bb] * ev->v[idx[a]];
  }
  for (int a = 0; a < NL; a++) {
    if (idx[a] < 0) continue;
    for (int bb = 0; bb < NL; bb++) {
      if (idx[bb] < 0) continue;
      double dfq = c.k * c.g[bb] + (bb == L_TP ? c.dk * d : 0.0);
      if (s->tc >= 0) dfq += (bb == L_TC ? -c.dk * d : 0.0) + s->cm * drate[bb];
      jac->dfdq[idx[a] * n + idx[bb]] += -c.g[a] * dfq;
      if (s->tc >= 0) jac->dfdq[idx[a] * n + idx[bb]] -= c.f * H[a][bb];
      jac->dfdv[idx[a] * n + idx[bb]] += -c.g[a] * s->cm * c.g[bb];
    }
  }
  if (s->lagrange)
    for (int a = 0; a < NL; a++) {
      if (idx[a] < 0 || c.dkq[a] == 0.0) continue;
      for (int bb = 0; bb < NL; bb++)
        if (idx[bb] >= 0) jac->dfdq[idx[a] * n + idx[bb]] -= c.dkq[a] * d * c.g[bb];
    }
}

static void outputs(const void* impl, const hze_eval* ev, double* out) {
  const mesh* s = impl;
  contact c;
  evaluate(s, ev, &c);
  int pairs;
  double dk, u = ev->q[s->tp] - at(ev->q, s->tc) - s->phase;
  stiffness(s, c.flank, c.flank ? s->phase2 - u : u, &dk, &pairs);
  out[0] = c.active < 0 ? -c.f : c.f; /* signed: negative on the cw faces */
  out[1] = c.k;
  out[2] = c.flank ? -c.delta : c.delta;
  out[3] = s->constant ? 0 : pairs;
  out[4] = c.f;
  out[5] = c.active;
}

/* 1/2 Km delta^2: conservative only with a constant stiffness (physics.md 7) */
static double energy(const void* impl, const hze_eval* ev) {
  const mesh* s = impl;
  contact c;
  evaluate(s, ev, &c);
  if (c.delta > 0 || s->linear) return 0.5 * c.k * c.delta * c.delta;
  return 0;
}

static void metadata(const void* impl, const hze_eval* ev, hze_meta* m) {
  const mesh* s = impl;
  double fp = fabs(ev->v[s->tp]) / (2 * M_PI), fg = fabs(ev->v[s->tg]) / (2 * M_PI);
  hze_meta_real(m, "f_pinion", fp, "Hz");
  hze_meta_real(m, "f_gear", fg, "Hz");
  if (s->tc >= 0) { /* the mesh turns with its carrier: teeth pass at the relative speed */
    double fc = ev->v[s->tc] / (2 * M_PI);
    hze_meta_real(m, "f_carrier", fabs(fc), "Hz");
    hze_meta_real(m, "GMF", s->t[0].z * fabs(ev->v[s->tp] / (2 * M_PI) - fc), "Hz");
  } else {
    hze_meta_real(m, "GMF", s->t[0].z * fp, "Hz");
  }
  hze_meta_real(m, "contact_ratio", s->eps, "");
  hze_meta_real(m, "k_mean", s->k_mean, "N/m");
  hze_meta_real(m, "k_min", s->k_min, "N/m");
  hze_meta_real(m, "k_max", s->k_max, "N/m");
  hze_meta_real(m, "damping", s->cm, "N*s/m");
  char buf[256] = "";
  for (int k = 0; k < s->nspall; k++) {
    char one[96];
    const spall_on* o = &s->spall[k];
    snprintf(one, sizeof one, "%s%s tooth %d%s: %.3g x %.3g x %.3g mm", k ? "; " : "",
             o->member ? "gear" : "pinion", o->tooth + 1, o->flank ? " (cw face)" : "",
             o->sp.ws * 1e3, o->sp.h * 1e3, (o->sp.s1 - o->sp.s0) * 1e3);
    strncat(buf, one, sizeof buf - strlen(buf) - 1);
  }
  hze_meta_text(m, "spalls", s->nspall ? buf : "none");
}

/* The mesh hook: the members' and the carrier's rotations and the tooth counts, for the
 * engine's planetary frequencies and operating point. */
static int mesh_of(const void* impl, hze_mesh* out) {
  const mesh* s = impl;
  out->pinion = s->tp;
  out->gear = s->tg;
  out->carrier = s->tc >= 0 ? s->tc : HZE_GROUND;
  out->z_pinion = s->t[0].z;
  out->z_gear = s->t[1].z;
  out->internal = s->internal;
  return 1;
}

/* 1 if the mesh touched at some evaluation of the run, 0 if it never carried load. */
static int carried_load(const void* impl, const double* work) {
  const mesh* s = impl;
  return work ? work[s->warn_slot] != 0.0 : 1;
}

/* Why a mesh that never touched may have carried nothing, by its contact mode. */
static const char* no_load_reason(const mesh* s) {
  if (s->flank_mode != 2 && !isfinite(s->backlash))
    return "carried no load during the run: does the driver turn the other way? loaded_flank = "
           "\"auto\" (the default) lets the torque choose the faces";
  return "carried no load during the run: no torque through it, or its teeth never meet (check "
         "the centre distance, the bodies' positions and the backlash)";
}

/* The after-run hook: a mesh that never touched during the run (the engine counts the warning). */
static int after_run(const void* impl, const double* work, char* msg, int n) {
  if (carried_load(impl, work)) return 0;
  snprintf(msg, (size_t)n, "%s", no_load_reason(impl));
  return 1;
}

void hzg_gear_mesh_tvms(const void* impl, hzg_tvms* out) {
  const mesh* s = impl;
  out->n = s->n;
  out->npair = s->npair;
  out->angle = s->angle;
  out->k = s->k;
  out->pairs = s->pairs;
  out->kpair = s->kpair;
  out->period = s->period;
  out->contact_ratio = s->eps;
  out->k_mean = s->k_mean;
  out->k_min = s->k_min;
  out->k_max = s->k_max;
  out->double_periods = s->eps - 1;
  out->single_periods = 2 - s->eps;
}

/* The "mesh_stiffness" table for tools (`hertz tvms`): the mesh's stiffness over its period,
 * total and per pair, with the contact ratio and the single/double-contact durations. */
static const char* const tables[] = {"mesh_stiffness", NULL};

static int table(const void* impl, const char* name, hze_table* t) {
  if (strcmp(name, "mesh_stiffness") != 0) return -1;
  hzg_tvms tv;
  hzg_gear_mesh_tvms(impl, &tv);
  if (hze_table_alloc(t, 4 + tv.npair, tv.n, 7)) return -1;
  int bad = hze_table_column(t, 0, "pinion_angle", "rad") | hze_table_column(t, 1, "mesh_phase", "") |
            hze_table_column(t, 2, "stiffness", "N/m") | hze_table_column(t, 3, "pairs", "");
  for (int j = 0; j < tv.npair; j++) {
    char nm[32];
    snprintf(nm, sizeof nm, "pair_%d", j + 1);
    bad |= hze_table_column(t, 4 + j, nm, "N/m");
  }
  for (int i = 0; i < tv.n; i++) {
    double* row = t->v + (size_t)i * (size_t)t->ncol;
    double phase = tv.angle[i] / tv.period;
    row[0] = tv.angle[i];
    row[1] = phase - (long)phase;
    row[2] = tv.k[i];
    row[3] = tv.pairs[i];
    for (int j = 0; j < tv.npair; j++) row[4 + j] = tv.kpair[i * tv.npair + j];
  }
  bad |= hze_table_value(t, 0, "period", "rad", tv.period) |
         hze_table_value(t, 1, "contact_ratio", "", tv.contact_ratio) |
         hze_table_value(t, 2, "k_mean", "N/m", tv.k_mean) | hze_table_value(t, 3, "k_min", "N/m", tv.k_min) |
         hze_table_value(t, 4, "k_max", "N/m", tv.k_max) |
         hze_table_value(t, 5, "single_periods", "", tv.single_periods) |
         hze_table_value(t, 6, "double_periods", "", tv.double_periods);
  return bad ? -1 : 0;
}

const hze_type hze_gear_mesh_type = {
    .abi_version = HZE_ABI_VERSION,
    .name = "gear_mesh",
    .doc = "Spur gear mesh: potential-energy time-varying mesh stiffness with fillet foundation, "
           "contact loss, backlash, tooth spall.",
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
    .tables = tables,
    .table = table,
    .after_run = after_run,
    .mesh = mesh_of,
};
