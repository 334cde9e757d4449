/*
 * linear_internal.h — what static.c, modes.c and frf.c share: the samples of an operating point
 * and the dense assembly of df/dq, df/dv over them (physics.md 14.1).
 */
#ifndef HZ_LINEAR_INTERNAL_H
#define HZ_LINEAR_INTERNAL_H

#include "hertz_linear.h"
#include "internal.h"

/* Largest model the dense analyses accept (the state-space eigenproblem is 2n x 2n). */
#define HZL_MAX_DOF 3000

/* Bodies carried round by a carrier (planets, their journals) whose steady motion the averaging
 * follows on its circle; more than this many are refused. */
#define HZL_MAX_CARRIED 256

/* Samples of the steady rotation: y_k = [q + v0 tau_k, v0], t_k = t + tau_k, equal weights.
 * A carried body's (x, y) instead turns about its carrier's centre at the carrier's speed w:
 * q_k = R(w tau_k) (P + u) - P, v_k = w J R(w tau_k) (P + u), u = (q_x, q_y) its displacement in
 * the carrier's frame, P its radius vector from the centre, read off its initial velocity
 * v0 = w J P (physics.md 14.1). */
typedef struct hzl_points {
  int n;             /* samples */
  double tau0, dtau; /* tau_k = tau0 + k dtau */
  double t;          /* time of the operating point */
  double window;     /* n dtau, or 0 when frozen */
  int ref;           /* reference DOF (held angle of the free rotation), -1 none */
  int ncar;          /* carried bodies (their x, y DOFs, carrier DOF, w, P) */
  int ncar_wanted;   /* carried bodies found (more than HZL_MAX_CARRIED: refused) */
  int car_x[HZL_MAX_CARRIED], car_y[HZL_MAX_CARRIED], car_c[HZL_MAX_CARRIED];
  double car_w[HZL_MAX_CARRIED], car_px[HZL_MAX_CARRIED], car_py[HZL_MAX_CARRIED];
} hzl_points;

/* The reference DOF and the averaging window of model m under options o. */
/* HZ_ERR_INPUT with a message when the model has element-owned states (not linearised yet). */
int hzl_no_states(const hz_model* m, hz_error* err);
void hzl_points_setup(const hz_model* m, const hz_point_options* o, hzl_points* p);
/* y_k (nstate) from the base state y (q, v; v is replaced by v0 unless frozen at y). */
void hzl_point_state(const hz_model* m, const hzl_points* p, int k, const double* y, double* yk);
/* Add w * df/dq and w * df/dv at (t, y) into dense row-major ndof x ndof Kq, Cv (either may be
 * NULL); and, when ke is not NULL, each element's w * df/dq over its bound DOFs (local, nl x nl,
 * at ke + keadr[e]). */
void hzl_accumulate(const hz_model* m, hz_data* d, double t, const double* y, double w, double* Kq,
                    double* Cv, double* ke, const int* keadr);
/* DOFs held by constraints (velocity constraints on one DOF): held[j] = 1.  Returns how many,
 * or -1 with err set for a constraint that couples several DOFs. */
int hzl_held_dofs(const hz_model* m, hz_data* d, const double* y, int* held, hz_error* err);

/* The calling thread's cancel check (hz_linear_set_cancel): non-zero to stop. */
int hzl_cancelled(void);
/* Estimated floating-point operations of the dense eigen-solve of n DOFs (symmetric: the
 * generalized n x n problem; else the 2n x 2n state-space one), both with eigenvectors. */
double hzl_modes_flops(int n, int symmetric);

#endif
