/*
 * hertz_linear.h — analysis at the operating point: static equilibrium, linearisation, modes,
 * frequency responses (physics.md 14).
 *
 * The operating point.  A rotating machine never sits still: its shafts turn at their nominal
 * speeds v0 (the model's initial velocities) and its contact stiffnesses vary with the angles.
 * hz_static_solve finds the displacements q about which it runs: the equilibrium of the forces
 * averaged over one revolution of its slowest rotating DOF, q(tau) = q + v0 tau, v = v0,
 * accelerations zero (or frozen at one angle of the drive, `frozen`).  A drivetrain's free
 * rotation (the direction v0, along which the averaged forces do not change) is fixed by holding
 * the angle of one reference DOF (the rotating DOF the most elements bind — the one the contacts
 * read, a pinion or a bearing's shaft — the fastest among equals) at its initial value; its
 * equation is replaced by the check that drive and load balance (a DOF held at a prescribed speed
 * is the reference instead, its constraint supplying the torque).  A model without a nominal speed
 * has no such reference: every DOF is solved for.
 *
 * The linearisation.  M = diag(masses), K = -df/dq, C = -df/dv from the elements' analytic
 * Jacobians, averaged the same way (so a gear mesh enters with its mean stiffness), and the
 * modes of M x'' + C x' + K x = 0.
 *
 * All arrays are plain C arrays owned by the caller unless a *_free function says otherwise.
 * Every function returns 0, or an hz_status with err filled.  Nothing prints or exits.
 */
#ifndef HERTZ_LINEAR_H
#define HERTZ_LINEAR_H

#include "hertz.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How the operating point is sampled (static solve, linearisation). */
typedef struct hz_point_options {
  int samples;  /* samples over the averaging window (one revolution of the slowest rotating
                   DOF); default 1024.  1, or a model at rest: one frozen configuration */
  int frozen;   /* 1: no averaging: the configuration with the reference DOF turned by `angle` */
  double angle; /* rad, with `frozen`: e.g. a gear mesh's angle (the drive and the pinion turn
                   together to within the twist) */
  double t;     /* time of the operating point, s (default 0) */
} hz_point_options;

typedef struct hz_static_options {
  hz_point_options point;
  double ftol;  /* residual tolerance relative to the largest load (default 1e-10) */
  int max_iter; /* Newton iterations (default 200) */
  int coarse_samples; /* a coarse start on this many configurations first, when `samples` is at
                         least 4x more (default 32; 0: none); the root is the full solve's */
} hz_static_options;

void hz_static_options_default(hz_static_options* o);

typedef struct hz_static_report {
  int iterations;    /* KINSOL nonlinear iterations (of the full solve) */
  double residual;   /* largest |mean force| left on a solved DOF, N or N*m */
  double load_scale; /* the largest element load at the initial state or the
                         solution, N or N*m (the residual's scale) */
  int ref_dof;       /* DOF whose angle is held (the drivetrain's reference), -1 when none */
  double net_load;   /* mean generalized force left along the free rotation, referred to
                        ref_dof (N*m): drive minus load; 0 when there is no reference */
  int samples;       /* configurations averaged */
  double window;     /* averaging window, s (0 when frozen) */
  int coarse_iterations; /* those of the coarse start before it (0: none; negative: it failed and
                          * the full solve started from the initial state) */
  int continuation_iterations; /* steps of the pseudo-transient continuation that took over
                                * where Newton's line search stalled (0: not needed) */
} hz_static_report;

/* Solve for the operating point.  y (nstate) receives q at equilibrium, v = v0, multipliers 0.
 * Fails with HZ_ERR_SOLVER and a message naming the DOFs when no equilibrium exists (a free body
 * under a net load, drive and load that do not balance at the nominal speeds) or the iteration
 * does not converge.  Constraints that hold a DOF at a prescribed speed hold its angle too and
 * fix the free rotation; their multipliers (the drive torques) are returned in y; the initial
 * velocities must meet them (HZ_ERR_INPUT otherwise).  Other constraints: HZ_ERR_INPUT. */
int hz_static_solve(const hz_model* m, hz_data* d, const hz_static_options* o, double* y,
                    hz_static_report* rep, hz_error* err);

/* Mean element outputs over the same samples as the solve (out: nout, aligned with out_name). */
int hz_point_outputs(const hz_model* m, hz_data* d, const hz_point_options* o, const double* y,
                     double* out, hz_error* err);

/* ---- linearisation ------------------------------------------------------------------------ */

/* M x'' + C x' + K x = F about an operating point, over the DOFs that are free to move (DOFs held
 * at a prescribed speed by a constraint are fixed).  Dense, row-major. */
typedef struct hz_linearization {
  int n;     /* DOFs kept */
  int* dof;  /* (n) model DOF of each kept row/column */
  double* M; /* (n) masses, kg or kg m^2 */
  double* K; /* (n x n) -df/dq */
  double* C; /* (n x n) -df/dv */
  /* per element e: its own -df/dq block over the kept DOFs, symmetrised, for strain energy
   * shares; entries kadr[e] .. kadr[e] + knum[e]^2 of Ke, local DOFs kdof[kdofadr[e] ...] */
  int nelem;
  int* kadr;    /* (nelem) */
  int* knum;    /* (nelem) kept DOFs the element touches */
  int* kdofadr; /* (nelem) */
  int* kdof;    /* (sum knum) index into 0..n-1 */
  double* Ke;   /* (sum knum^2) */
} hz_linearization;

/* Linearise at y (nstate; NULL: the static operating point, solved here).  Averaging as in o;
 * pass frozen = 1 to linearise at exactly y (e.g. a state from a transient run). */
int hz_linearize(const hz_model* m, hz_data* d, const double* y, const hz_point_options* o,
                 hz_linearization* lin, hz_error* err);
void hz_linearization_free(hz_linearization* lin);

/* ---- modes ------------------------------------------------------------------------------- */

typedef struct hz_modes_options {
  hz_point_options point;
  int count;          /* modes to keep, lowest first; 0: all */
  double cluster_tol; /* relative frequency difference below which modes count as one
                         degenerate set (default 1e-6) */
  double rigid_hz;    /* |eigenvalue| / 2 pi below which a root is a rigid-body (or overdamped
                         drift) root, excluded (default 1e-3 Hz) */
} hz_modes_options;

void hz_modes_options_default(hz_modes_options* o);

typedef enum hz_modes_method {
  HZ_MODES_SYMMETRIC = 0,  /* undamped, K symmetric: generalized symmetric problem (dsygvd) */
  HZ_MODES_STATE_SPACE = 1 /* damped or nonsymmetric: 2n first-order problem (dgeev) */
} hz_modes_method;

typedef struct hz_modes_result {
  int nmode;         /* oscillatory modes kept, ascending natural frequency */
  int ndof;          /* model DOFs (shape columns) */
  int nelem;         /* model elements (energy columns) */
  int method;        /* hz_modes_method */
  int nrigid;        /* rigid-body / zero-frequency roots excluded */
  int noverdamped;   /* real (non-oscillatory) roots excluded, other than rigid ones */
  int nheld;         /* DOFs held by constraints (not in the problem) */
  double* freq_hz;   /* (nmode) undamped natural frequency |lambda| / 2 pi */
  double* damped_hz; /* (nmode) damped frequency Im(lambda) / 2 pi */
  double* damping;   /* (nmode) damping ratio -Re(lambda) / |lambda| */
  int* multiplicity; /* (nmode) size of the degenerate set the mode belongs to */
  int* set;          /* (nmode) index of the first mode of that set */
  double* shape;     /* (nmode x ndof) real mode shape, largest |entry| 1 and positive; 0 on held
                        DOFs.  Complex modes: the shape rotated to make that entry real, then its
                        real part */
  double* strain;    /* (nmode x nelem) share of each element in the modal strain energy */
  double* kinetic;   /* (nmode x nelem) share of each body (the element that created the DOFs) in
                        the modal kinetic energy; 0 for non-bodies */
} hz_modes_result;

/* Modes at y (nstate; NULL: the static operating point).  r is filled; free with hz_modes_free. */
int hz_modes(const hz_model* m, hz_data* d, const double* y, const hz_modes_options* o,
             hz_modes_result* r, hz_error* err);
/* The same from an existing linearisation. */
int hz_modes_of(const hz_model* m, const hz_linearization* lin, const hz_modes_options* o,
                hz_modes_result* r, hz_error* err);
void hz_modes_free(hz_modes_result* r);

/* ---- cost and cancelling ------------------------------------------------------------------ */

/* The work of a linear analysis is bounded (HERTZ_MAX_LINEAR_GFLOP, docs/security.md): the
 * dense eigen-solve of hz_modes is estimated before it starts (about 10 n^3 floating-point
 * operations for the symmetric problem, 200 n^3 for the damped state-space one) and an FRF from
 * its first sparse factorisation times the number of frequencies (sparse flops counted 20 times:
 * they run about that much slower); above the budget they fail
 * with HZ_ERR_INPUT and a message saying how to raise it.
 *
 * Cancelling: the analyses (hz_linearize, hz_modes, hz_frf) call the calling thread's cancel
 * check between their steps (every sample of the averaging, before the eigen-solve, every
 * frequency) and stop with HZ_ERR_CANCELLED when it returns non-zero.  The check is per thread:
 * set it in the thread that runs the analysis; NULL removes it.  A single LAPACK call is not
 * interrupted: the budget bounds it. */
#ifndef HZ_ERR_CANCELLED
#define HZ_ERR_CANCELLED 5 /* as hertz_dataset.h */
#endif
typedef int (*hz_cancel_fn)(void* user);
void hz_linear_set_cancel(hz_cancel_fn fn, void* user);

/* ---- frequency response ------------------------------------------------------------------ */

/* Receptance-based accelerance: for each frequency f_hz[k] (Hz), x solves
 * (K - w^2 M + i w C) x = e_in (a unit force or moment on DOF `in`), and the response at DOF
 * `out` is the acceleration -w^2 x_out (m/s^2 per N, or rad/s^2 per N*m).  re, im: (nf).
 * Sparse LU (KLU) per frequency; bounded and cancellable as above. */
int hz_frf(const hz_model* m, const hz_linearization* lin, int in, int out, const double* f_hz,
           int nf, double* re, double* im, hz_error* err);

/* ---- Campbell diagrams ------------------------------------------------------------------- */

/* Crossings of a mode curve f_mode(p) with an excitation line f_exc(p), both sampled at the same
 * np parameter values p: linear interpolation in each interval where f_mode - f_exc changes sign.
 * Writes up to maxc crossings (parameter, frequency) and returns how many were found. */
int hz_campbell_crossings(const double* p, const double* f_mode, const double* f_exc, int np,
                          double* cross_p, double* cross_f, int maxc);

#ifdef __cplusplus
}
#endif
#endif /* HERTZ_LINEAR_H */
