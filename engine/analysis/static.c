/*
 * static.c — the operating point of a machine: static equilibrium about its mean speeds, solved
 * with KINSOL on the elements' analytic Jacobians (physics.md 14.2).
 *
 * Unknowns: the displacements and angles q of every DOF but the reference (the held angle of the
 * drivetrain's free rotation).  Equations: the mean generalized force on each of those DOFs over
 * the samples of one revolution, zero.  The dropped equation — the reference DOF's own — is what
 * is left along the free rotation: drive minus load, checked afterwards.  The Newton matrix is the
 * averaged df/dq with a small mass-proportional shift, so that a contact with clearance, which
 * has no stiffness until it closes, does not make the first steps singular (the shift changes the
 * path, not the solution); steps are capped so that such a first step cannot jump far into the
 * contacts.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kinsol/kinsol.h>
#include <lapacke.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "linear_internal.h"
#include "sundials_compat.h"

/* configurations of the static solve's coarse start (hz_static_options.coarse_samples) */
#define COARSE_SAMPLES 32

/* The work budget of one solve: element evaluations (one element's forces or Jacobian at one
 * sample), in millions, from HERTZ_STATIC_WORK_M (docs/security.md); about 20 s at the 4e-8 s an
 * evaluation of the reference gearbox.  A solve is refused up front when the full samples' passes
 * of a start that the coarse one has brought near the root (3 iterations, forces and Jacobian
 * each) would exceed it, and stopped when the passes it makes do. */
#define STATIC_WORK_M 500L
#define STATIC_WORK_ENV "HERTZ_STATIC_WORK_M"
#define STATIC_PASSES 6

static double static_work_budget(void) {
  const char* s = getenv(STATIC_WORK_ENV);
  if (s && *s) {
    char* end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (!*end && errno == 0 && v > 0 && v <= (1L << 40)) return 1e6 * (double)v;
  }
  return 1e6 * (double)STATIC_WORK_M;
}

#if SUNDIALS_VERSION_MAJOR < 7
/* KINSOL's messages stay inside: the report and err say what happened */
static void quiet_kin(int code, const char* module, const char* fn, char* msg, void* user) {
  (void)code, (void)module, (void)fn, (void)msg, (void)user;
}
#define HZ_SILENCE_KIN(mem, ctx) KINSetErrHandlerFn((mem), quiet_kin, NULL)
#else
#define HZ_SILENCE_KIN(mem, ctx) SUNContext_ClearErrHandlers(ctx)
#endif

void hz_static_options_default(hz_static_options* o) {
  memset(o, 0, sizeof *o);
  o->point.samples = 1024;
  o->ftol = 1e-10;
  o->max_iter = 200;
  o->coarse_samples = COARSE_SAMPLES;
}

/* ---- samples of the steady rotation -------------------------------------------------------- */

static int ends_with(const char* s, const char* suffix) {
  size_t n = strlen(s), k = strlen(suffix);
  return n >= k && strcmp(s + n - k, suffix) == 0;
}

/* An angle that carries bodies round: the carrier of a carried gear mesh (hze_type.mesh), or
 * an angle bound by an element that carries its points round it (HZE_TYPE_CARRIES: a pin). */
static int is_carrier(const hz_model* m, int c) {
  for (int e = 0; e < m->nelem; e++) {
    const hze_type* ty = m->elem_type[e];
    const int* loc = m->loc_dof + m->elem_locadr[e];
    int nl = m->elem_locnum[e];
    hze_mesh h;
    if (ty->mesh && ty->mesh(m->elem_impl[e], &h)) {
      if (h.carrier >= 0 && h.carrier < nl && loc[h.carrier] == c) return 1;
    } else if (ty->flags & HZE_TYPE_CARRIES) {
      for (int a = 0; a < nl; a++)
        if (loc[a] == c) return 1;
    }
  }
  return 0;
}

/* The carried bodies: a body's (x, y) that moves at the start (v0 != 0) and is bound, by some
 * element, together with a turning carrier (is_carrier, v0 != 0).  In the steady motion such a
 * body goes round on the carrier, not along a straight line: a planet, its journal.  Its radius
 * vector from the carrier's centre follows from v0 = w J P. */
static void find_carried(const hz_model* m, hzl_points* p) {
  for (int jx = 0; jx < m->ndof; jx++) {
    if (m->dof_kind[jx] == HZE_ANGLE || !ends_with(m->dof_name[jx], ".x")) continue;
    int jy = -1;
    for (int j = 0; j < m->ndof && jy < 0; j++)
      if (j != jx && m->dof_elem[j] == m->dof_elem[jx] && m->dof_kind[j] != HZE_ANGLE &&
          ends_with(m->dof_name[j], ".y"))
        jy = j;
    if (jy < 0 || (m->v0[jx] == 0.0 && m->v0[jy] == 0.0)) continue;
    int carrier = -1;
    for (int e = 0; e < m->nelem && carrier < 0; e++) {
      const int* loc = m->loc_dof + m->elem_locadr[e];
      int nl = m->elem_locnum[e], binds = 0;
      for (int a = 0; a < nl; a++) binds |= loc[a] == jx || loc[a] == jy;
      for (int a = 0; a < nl && binds && carrier < 0; a++)
        if (m->dof_kind[loc[a]] == HZE_ANGLE && m->v0[loc[a]] != 0.0 && is_carrier(m, loc[a]))
          carrier = loc[a];
    }
    if (carrier < 0) continue;
    if (p->ncar_wanted++ >= HZL_MAX_CARRIED) continue;
    int i = p->ncar++;
    double w = m->v0[carrier];
    p->car_x[i] = jx, p->car_y[i] = jy, p->car_c[i] = carrier, p->car_w[i] = w;
    p->car_px[i] = m->v0[jy] / w;
    p->car_py[i] = -m->v0[jx] / w;
  }
}

void hzl_points_setup(const hz_model* m, const hz_point_options* o, hzl_points* p) {
  memset(p, 0, sizeof *p);
  find_carried(m, p);
  p->t = o->t;
  p->ref = -1;
  double vmax = 0.0, vslow = HUGE_VAL;
  for (int j = 0; j < m->ndof; j++)
    if (m->dof_kind[j] == HZE_ANGLE) vmax = fmax(vmax, fabs(m->v0[j]));
  if (vmax > 0) {
    /* the rotation the most elements bind (the one the contacts read: a pinion, a bearing's
     * shaft), the fastest among equals, the first among those */
    int best = -1;
    for (int j = 0; j < m->ndof; j++) {
      if (m->dof_kind[j] != HZE_ANGLE || !(fabs(m->v0[j]) > 0)) continue;
      int nb = 0;
      for (int l = 0; l < m->nlocal; l++) nb += m->loc_dof[l] == j;
      if (nb > best || (nb == best && fabs(m->v0[j]) > fabs(m->v0[p->ref]))) best = nb, p->ref = j;
    }
    for (int j = 0; j < m->ndof; j++)
      if (m->dof_kind[j] == HZE_ANGLE && fabs(m->v0[j]) > 1e-9 * vmax)
        vslow = fmin(vslow, fabs(m->v0[j]));
  }
  if (p->ref < 0 || o->frozen || o->samples <= 1) {
    p->n = 1;
    /* the reference turned by `angle` in its own sense of rotation */
    p->tau0 = (o->frozen && p->ref >= 0) ? o->angle / fabs(m->v0[p->ref]) : 0.0;
    p->dtau = 0.0;
    p->window = 0.0;
    return;
  }
  p->n = o->samples;
  p->window = 2.0 * M_PI / vslow;
  p->dtau = p->window / p->n;
  p->tau0 = 0.0;
}

void hzl_point_state(const hz_model* m, const hzl_points* p, int k, const double* y, double* yk) {
  int nd = m->ndof;
  double tau = p->tau0 + k * p->dtau;
  for (int j = 0; j < nd; j++) {
    yk[j] = y[j] + m->v0[j] * tau;
    yk[nd + j] = p->ref >= 0 ? m->v0[j] : y[nd + j];
  }
  for (int c = m->zadr; c < m->nstate; c++) yk[c] = y[c]; /* element states, multipliers */
  for (int i = 0; i < p->ncar; i++) {
    int jx = p->car_x[i], jy = p->car_y[i];
    double w = p->car_w[i], a = w * tau, h = sin(0.5 * a);
    double c = cos(a), s = sin(a), cm1 = -2.0 * h * h; /* cos a - 1 without cancellation */
    double px = p->car_px[i], py = p->car_py[i], ux = y[jx], uy = y[jy];
    /* R (P + u) - P, exactly u at tau = 0 */
    yk[jx] = cm1 * px - s * py + c * ux - s * uy;
    yk[jy] = s * px + cm1 * py + s * ux + c * uy;
    if (p->ref >= 0) {
      double X = px + ux, Y = py + uy;
      yk[nd + jx] = -w * (s * X + c * Y);
      yk[nd + jy] = w * (c * X - s * Y);
    }
  }
}


static void element_jacobian(const hz_model* m, hz_data* d, int e, double t, const double* y) {
  int nl = m->elem_locnum[e], nk = m->elem_connum[e];
  hze_eval ev;
  hz_gather(m, d, e, t, y, &ev);
  memset(d->jq, 0, (size_t)(nl * nl) * sizeof(double));
  memset(d->jv, 0, (size_t)(nl * nl) * sizeof(double));
  hze_jac jac = {.dfdq = d->jq, .dfdv = d->jv}; /* no element states here: see hzl_no_states */
  if (nk) {
    memset(d->jl, 0, (size_t)(nl * nk) * sizeof(double));
    memset(d->jgq, 0, (size_t)(nl * nk) * sizeof(double));
    memset(d->jgv, 0, (size_t)(nl * nk) * sizeof(double));
    jac.dfdl = d->jl, jac.dgdq = d->jgq, jac.dgdv = d->jgv;
  }
  m->elem_type[e]->jacobian(m->elem_impl[e], &ev, &jac);
}

void hzl_accumulate(const hz_model* m, hz_data* d, double t, const double* y, double w, double* Kq,
                    double* Cv, double* ke, const int* keadr) {
  int nd = m->ndof;
  for (int e = 0; e < m->nelem; e++) {
    if (!m->elem_type[e]->jacobian) continue;
    int adr = m->elem_locadr[e], nl = m->elem_locnum[e];
    element_jacobian(m, d, e, t, y);
    for (int a = 0; a < nl; a++) {
      if (!m->loc_forced[adr + a]) continue;
      int ja = m->loc_dof[adr + a];
      for (int b = 0; b < nl; b++) {
        int jb = m->loc_dof[adr + b];
        if (Kq) Kq[(size_t)ja * nd + jb] += w * d->jq[a * nl + b];
        if (Cv) Cv[(size_t)ja * nd + jb] += w * d->jv[a * nl + b];
        if (ke) ke[keadr[e] + a * nl + b] += w * d->jq[a * nl + b];
      }
    }
  }
}

int hzl_held_dofs(const hz_model* m, hz_data* d, const double* y, int* held, hz_error* err) {
  memset(held, 0, (size_t)m->ndof * sizeof *held);
  int count = 0;
  for (int e = 0; e < m->nelem; e++) {
    int nk = m->elem_connum[e], nl = m->elem_locnum[e], adr = m->elem_locadr[e];
    if (!nk) continue;
    if (!m->elem_type[e]->jacobian)
      return hzu_error(err, HZ_ERR_INPUT, "element '%s' (%s): a constraint without a Jacobian",
                       m->elem_name[e], m->elem_src[e]);
    element_jacobian(m, d, e, 0.0, y);
    for (int k = 0; k < nk; k++) {
      int on = -1, many = 0;
      for (int b = 0; b < nl; b++) {
        if (d->jgq[k * nl + b] != 0.0) many = 1;
        if (d->jgv[k * nl + b] != 0.0) many |= on >= 0, on = b;
      }
      if (many || on < 0)
        return hzu_error(err, HZ_ERR_INPUT,
                         "element '%s' (%s): only constraints that hold one DOF's speed can be "
                         "linearised",
                         m->elem_name[e], m->elem_src[e]);
      int j = m->loc_dof[adr + on];
      if (!held[j]) count++;
      held[j] = 1;
    }
  }
  return count;
}

/* ---- the nonlinear solve ------------------------------------------------------------------ */

typedef struct solve_ctx {
  const hz_model* m;
  hz_data* d;
  hzl_points pts;
  int n;         /* unknowns */
  int* idx;      /* (n) DOF of unknown i */
  double* y;     /* (nstate) base state */
  double* yk;    /* (nstate) one sample */
  double* fmean; /* (ndof) */
  double* Kq;    /* (ndof x ndof) mean df/dq */
  double* shift; /* (ndof) mass-proportional shift of the Newton matrix */
  int* car_of;   /* (ndof) carried body of each DOF (hzl_points), -1 */
  double work, max_work; /* element evaluations so far, and the budget */
  int failed;    /* 1: a force not finite; 2: the work budget spent */
} solve_ctx;

/* One averaging pass charged to the budget: 1 when it would exceed it (c->failed = 2), or when
 * the caller cancelled the analysis (c->failed = 3; hz_linear_set_cancel). */
static int charge(solve_ctx* c) {
  if (hzl_cancelled()) return c->failed = 3, 1;
  c->work += (double)c->pts.n * c->m->nelem;
  if (c->work <= c->max_work) return 0;
  c->failed = 2;
  return 1;
}

static void set_unknowns(solve_ctx* c, const double* u) {
  for (int i = 0; i < c->n; i++) c->y[c->idx[i]] = u[i];
}

/* The mean generalized forces: the equations of the operating point.  A carried body's force is
 * taken in its carrier's frame, R(-w tau) f, and must supply its centripetal force there:
 * m a = f with a = -w^2 R(w tau) (P + u) gives R(-w tau) f + m w^2 (P + u) = 0 at every sample
 * (a fixed-frame mean of f would be a mean over directions that turn). */
static int mean_forces(const hz_model* m, hz_data* d, const hzl_points* p, const double* y,
                       double* yk, double* fmean) {
  memset(fmean, 0, (size_t)m->ndof * sizeof *fmean);
  for (int k = 0; k < p->n; k++) {
    hzl_point_state(m, p, k, y, yk);
    if (hz_assemble_forces(m, d, p->t + p->tau0 + k * p->dtau, yk)) return -1;
    for (int i = 0; i < p->ncar; i++) {
      int jx = p->car_x[i], jy = p->car_y[i];
      double a = p->car_w[i] * (p->tau0 + k * p->dtau), c = cos(a), s = sin(a);
      double fx = d->f[jx], fy = d->f[jy];
      d->f[jx] = c * fx + s * fy;
      d->f[jy] = -s * fx + c * fy;
    }
    for (int j = 0; j < m->ndof; j++) fmean[j] += d->f[j] / p->n;
  }
  for (int i = 0; i < p->ncar; i++) {
    int jx = p->car_x[i], jy = p->car_y[i];
    double w2 = p->car_w[i] * p->car_w[i];
    fmean[jx] += m->dof_mass[jx] * w2 * (p->car_px[i] + y[jx]);
    fmean[jy] += m->dof_mass[jy] * w2 * (p->car_py[i] + y[jy]);
  }
  return 0;
}

/* Sample k's d f / d u into Kq with weight wt, where a carried body's u enters its q and v through
 * the turn R(w tau) and its row is taken in the carrier's frame (mean_forces):
 *   d q_x / d u = (c, -s), d q_y / d u = (s, c), d v_x / d u = w (-s, -c), d v_y / d u = w (c, -s),
 *   row x of the carrier frame = c f_x + s f_y, row y = -s f_x + c f_y.
 * car_of[j]: the carried body of DOF j, or -1. */
static void accumulate_carried(const hz_model* m, hz_data* d, const hzl_points* p, int k,
                               const double* yk, const int* car_of, double wt, double* Kq) {
  int nd = m->ndof;
  double t = p->t + p->tau0 + k * p->dtau, tau = p->tau0 + k * p->dtau;
  for (int e = 0; e < m->nelem; e++) {
    if (!m->elem_type[e]->jacobian) continue;
    int adr = m->elem_locadr[e], nl = m->elem_locnum[e];
    element_jacobian(m, d, e, t, yk);
    for (int a = 0; a < nl; a++) {
      if (!m->loc_forced[adr + a]) continue;
      int ja = m->loc_dof[adr + a], ra[2], nr = 1;
      double rc[2] = {1.0, 0.0};
      ra[0] = ja;
      if (car_of[ja] >= 0) {
        int i = car_of[ja];
        double ang = p->car_w[i] * tau, c = cos(ang), s = sin(ang);
        int isx = ja == p->car_x[i];
        ra[0] = p->car_x[i], ra[1] = p->car_y[i], nr = 2;
        rc[0] = isx ? c : s, rc[1] = isx ? -s : c;
      }
      for (int b = 0; b < nl; b++) {
        int jb = m->loc_dof[adr + b];
        double kq = d->jq[a * nl + b], kv = d->jv[a * nl + b];
        int cb[2] = {jb, 0}, nc = 1;
        double cq[2] = {kq, 0.0};
        if (car_of[jb] >= 0) {
          int i = car_of[jb];
          double w = p->car_w[i], ang = w * tau, c = cos(ang), s = sin(ang);
          cb[0] = p->car_x[i], cb[1] = p->car_y[i], nc = 2;
          if (jb == p->car_x[i])
            cq[0] = c * kq - w * s * kv, cq[1] = -s * kq - w * c * kv;
          else
            cq[0] = s * kq + w * c * kv, cq[1] = c * kq - w * s * kv;
        }
        for (int r = 0; r < nr; r++)
          for (int q = 0; q < nc; q++) Kq[(size_t)ra[r] * nd + cb[q]] += wt * rc[r] * cq[q];
      }
    }
  }
}

static void mean_stiffness(const hz_model* m, hz_data* d, const hzl_points* p, const int* car_of,
                           const double* y, double* yk, double* Kq) {
  memset(Kq, 0, (size_t)m->ndof * m->ndof * sizeof *Kq);
  for (int k = 0; k < p->n; k++) {
    hzl_point_state(m, p, k, y, yk);
    if (p->ncar)
      accumulate_carried(m, d, p, k, yk, car_of, 1.0 / p->n, Kq);
    else
      hzl_accumulate(m, d, p->t + p->tau0 + k * p->dtau, yk, 1.0 / p->n, Kq, NULL, NULL, NULL);
  }
  for (int i = 0; i < p->ncar; i++) { /* the centripetal term of mean_forces */
    int jx = p->car_x[i], jy = p->car_y[i];
    double w2 = p->car_w[i] * p->car_w[i];
    Kq[(size_t)jx * m->ndof + jx] += m->dof_mass[jx] * w2;
    Kq[(size_t)jy * m->ndof + jy] += m->dof_mass[jy] * w2;
  }
}

/* The largest load an element applies at the base configuration (also the balanced ones: a motor
 * against a brake), and the largest mean force: the scale of the residual. */
static double load_scale(const hz_model* m, hz_data* d, solve_ctx* c) {
  double load = 0;
  for (int j = 0; j < m->ndof; j++) load = fmax(load, fabs(c->fmean[j]));
  hzl_point_state(m, &c->pts, 0, c->y, c->yk);
  for (int e = 0; e < m->nelem; e++) {
    const hze_type* ty = m->elem_type[e];
    if (!ty->forces) continue;
    hze_eval ev;
    hz_gather(m, d, e, c->pts.t + c->pts.tau0, c->yk, &ev);
    int nl = m->elem_locnum[e];
    memset(d->lf, 0, (size_t)nl * sizeof *d->lf);
    ty->forces(m->elem_impl[e], &ev, d->lf, m->elem_connum[e] ? d->g : NULL);
    for (int a = 0; a < nl; a++)
      if (isfinite(d->lf[a])) load = fmax(load, fabs(d->lf[a]));
  }
  return load;
}

static int kin_f(N_Vector uu, N_Vector fv, void* user) {
  solve_ctx* c = user;
  if (c->failed >= 2 || charge(c)) return -1; /* the budget: unrecoverable */
  set_unknowns(c, N_VGetArrayPointer(uu));
  if (mean_forces(c->m, c->d, &c->pts, c->y, c->yk, c->fmean)) return c->failed = 1, 1;
  double* f = N_VGetArrayPointer(fv);
  for (int i = 0; i < c->n; i++) f[i] = c->fmean[c->idx[i]];
  return 0;
}

static int kin_jac(N_Vector uu, N_Vector fu, SUNMatrix J, void* user, N_Vector t1, N_Vector t2) {
  (void)fu, (void)t1, (void)t2;
  solve_ctx* c = user;
  int nd = c->m->ndof;
  if (c->failed >= 2 || charge(c)) return -1;
  set_unknowns(c, N_VGetArrayPointer(uu));
  mean_stiffness(c->m, c->d, &c->pts, c->car_of, c->y, c->yk, c->Kq);
  for (int jc = 0; jc < c->n; jc++) {
    double* col = SUNDenseMatrix_Column(J, jc);
    for (int i = 0; i < c->n; i++) col[i] = c->Kq[(size_t)c->idx[i] * nd + c->idx[jc]];
    col[jc] -= c->shift[c->idx[jc]];
  }
  return 0;
}

/* Residual of the unknowns u: F (n), its largest entry; -1 when a force is not finite. */
static int residual(solve_ctx* c, const double* u, double* F, double* fmax_out) {
  if (c->failed >= 2 || charge(c)) return -1;
  set_unknowns(c, u);
  if (mean_forces(c->m, c->d, &c->pts, c->y, c->yk, c->fmean)) return -1;
  double fm = 0;
  for (int i = 0; i < c->n; i++) {
    F[i] = c->fmean[c->idx[i]];
    if (!isfinite(F[i])) return -1;
    fm = fmax(fm, fabs(F[i]));
  }
  *fmax_out = fm;
  return 0;
}

/* Newton with an energy line search (physics.md 14.2), where KINSOL's line search stalls on the
 * contacts' kinks: a clearance that must close before anything holds a body (a planet in its
 * bearing), with a mechanism through the gap that carries the load; a backlash; a carried
 * body's centripetal force.  The step p solves (S - J) p = f, S the shift; it is held within
 * 1 mm / 1 rad.  Along it phi(l) = p . f(u + l p) is the work the forces still do: positive
 * while the potential falls, its root the potential's minimum along p.  l = 1 is taken unless
 * it goes past that minimum by more than half the work at the start (the first step through a
 * clearance runs deep into the contact beyond it); then the root is bracketed and found by the
 * Illinois rule, a force that is not finite counting as past it.  0: the largest mean force is
 * at most tol; 1: not within max_iter; -1: out of memory. */
static int continuation(solve_ctx* c, double* u, const double* usa, double tol, int max_iter,
                        int* iters) {
  int n = c->n, nd = c->m->ndof, rc = 1;
  double* A = malloc((size_t)n * n * sizeof *A);
  double* F = malloc((size_t)n * sizeof *F);
  double* Ft = malloc((size_t)n * sizeof *Ft);
  double* p = malloc((size_t)n * sizeof *p);
  double* ut = malloc((size_t)n * sizeof *ut);
  lapack_int* piv = malloc((size_t)n * sizeof *piv);
  if (!A || !F || !Ft || !p || !ut || !piv) {
    rc = -1;
    goto out;
  }
  double fn = 0;
  if (residual(c, u, F, &fn)) goto out;
  for (int it = 0; it < max_iter && fn > tol; it++) {
    *iters += 1;
    if (charge(c)) break;
    set_unknowns(c, u);
    mean_stiffness(c->m, c->d, &c->pts, c->car_of, c->y, c->yk, c->Kq);
    int info = 1;
    for (double sig = 1.0; info && sig < 1e13; sig *= 100.0) {
      for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) A[(size_t)i * n + j] = -c->Kq[(size_t)c->idx[i] * nd + c->idx[j]];
        A[(size_t)i * n + i] += sig * c->shift[c->idx[i]];
        p[i] = F[i];
      }
      info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, A, n, piv, p, 1);
    }
    if (info) break;
    double big = 0, phi0 = 0;
    for (int i = 0; i < n; i++) big = fmax(big, fabs(p[i]) * usa[i]);
    double cap = big > 1e3 ? 1e3 / big : 1.0;
    for (int i = 0; i < n; i++) phi0 += (p[i] *= cap) * F[i];
    if (!(phi0 > 0)) break; /* not a direction the forces push along */
    /* the bracket [lo, hi] of phi's root: phi(lo) > 0, phi(hi) < 0 (or not finite) */
    double l = 1.0, lo = 0.0, plo = phi0, hi = 0.0, phi_hi = 0.0, ft = 0;
    int found = 0, kept = 0; /* kept: +1 / -1 when the same end moved twice (Illinois) */
    for (int ev = 0; ev < 60; ev++) {
      double phi = -HUGE_VAL;
      for (int i = 0; i < n; i++) ut[i] = u[i] + l * p[i];
      if (!residual(c, ut, Ft, &ft)) {
        phi = 0;
        for (int i = 0; i < n; i++) phi += p[i] * Ft[i];
      }
      if (isfinite(phi) && phi >= -0.5 * phi0 && (l == 1.0 || phi <= 0.5 * phi0)) {
        found = 1;
        break;
      }
      if (phi > 0) {
        lo = l, plo = phi;
        if (kept == -1 && isfinite(phi_hi)) phi_hi *= 0.5;
        kept = -1;
      } else {
        hi = l, phi_hi = phi;
        if (kept == 1) plo *= 0.5;
        kept = 1;
      }
      l = isfinite(phi_hi) ? lo + (hi - lo) * plo / (plo - phi_hi) : 0.5 * (lo + hi);
      if (!(l > lo && l < hi)) l = 0.5 * (lo + hi);
    }
    if (!found) break;
    for (int i = 0; i < n; i++) u[i] = ut[i], F[i] = Ft[i];
    fn = ft;
  }
  if (fn <= tol) rc = 0;
out:
  set_unknowns(c, u);
  free(A);
  free(F);
  free(Ft);
  free(p);
  free(ut);
  free(piv);
  return rc;
}

/* Names of the DOFs with the largest entries of a direction, for messages. */
static void describe(const hz_model* m, const double* dir, const int* idx, int n, char* buf,
                     size_t len) {
  double big = 0;
  for (int i = 0; i < n; i++) big = fmax(big, fabs(dir[i]));
  buf[0] = 0;
  int shown = 0;
  for (int i = 0; i < n && shown < 6; i++)
    if (fabs(dir[i]) > 0.1 * big) {
      snprintf(buf + strlen(buf), len - strlen(buf), "%s'%s'", shown ? ", " : "",
               m->dof_name[idx ? idx[i] : i]);
      shown++;
    }
}

/* After a failure: a direction the solved DOFs can move along without stiffness, and its load. */
static void explain_singular(solve_ctx* c, hz_error* err) {
  const hz_model* m = c->m;
  int n = c->n, nd = m->ndof;
  double* A = malloc((size_t)n * n * sizeof *A);
  double* s = malloc((size_t)n * sizeof *s);
  double* vt = malloc((size_t)n * n * sizeof *vt);
  double* sup = malloc((size_t)(n > 1 ? n : 2) * sizeof *sup);
  if (!A || !s || !vt || !sup) goto done;
  mean_stiffness(m, c->d, &c->pts, c->car_of, c->y, c->yk, c->Kq);
  mean_forces(m, c->d, &c->pts, c->y, c->yk, c->fmean);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) A[(size_t)i * n + j] = c->Kq[(size_t)c->idx[i] * nd + c->idx[j]];
  /* scale rows and columns by the diagonal so translations and rotations compare */
  double* dsc = sup;
  for (int i = 0; i < n; i++) {
    double a = fabs(A[(size_t)i * n + i]);
    dsc[i] = a > 0 ? 1.0 / sqrt(a) : 1.0;
  }
  double amax = 0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) amax = fmax(amax, fabs(A[(size_t)i * n + j] *= dsc[i] * dsc[j]));
  double* superb = malloc((size_t)(n > 1 ? n : 2) * sizeof *superb);
  if (!superb) goto done;
  int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', n, n, A, n, s, NULL, 1, vt, n, superb);
  free(superb);
  if (info == 0 && s[n - 1] <= 1e-9 * s[0]) {
    double* dir = vt + (size_t)(n - 1) * n; /* the last right singular vector */
    double load = 0, norm = 0;
    for (int i = 0; i < n; i++) {
      dir[i] *= dsc[i];
      norm += dir[i] * dir[i];
    }
    norm = sqrt(norm);
    for (int i = 0; i < n; i++) load += dir[i] / norm * c->fmean[c->idx[i]];
    char names[512];
    describe(m, dir, c->idx, n, names, sizeof names);
    hzu_error(err, HZ_ERR_SOLVER,
              "static: no equilibrium: %s can move freely (no stiffness holds %s) and %s", names,
              "it", fabs(load) > 0 ? "carries a net load" : "nothing fixes its position");
    if (fabs(load) > 0) {
      size_t l = strlen(err->msg);
      snprintf(err->msg + l, sizeof err->msg - l, " of %.6g (N or N*m along that motion)", load);
    }
  }
done:
  free(A);
  free(s);
  free(vt);
  free(sup);
}

/* The linear analyses work on [q | v | lambda]; element-owned states (a sensor filter, friction
 * states) are not linearised yet, so a model with them is refused rather than half-analysed. */
int hzl_no_states(const hz_model* m, hz_error* err) {
  if (!m->nzstate) return 0;
  return hzu_error(err, HZ_ERR_INPUT,
                   "element '%s' has states of its own (%s); static and modal analysis do not "
                   "handle element states yet",
                   m->elem_name[m->z_elem[0]], m->z_name[0]);
}

int hz_static_solve(const hz_model* m, hz_data* d, const hz_static_options* o, double* y,
                    hz_static_report* rep, hz_error* err) {
  if (hzl_no_states(m, err)) return HZ_ERR_INPUT;
  hz_static_report r;
  memset(&r, 0, sizeof r);
  r.ref_dof = -1;
  if (m->ndof > HZL_MAX_DOF)
    return hzu_error(err, HZ_ERR_INPUT, "static: %d DOFs, the dense solve handles at most %d",
                     m->ndof, HZL_MAX_DOF);
  if (!(o->ftol > 0) || o->max_iter < 1)
    return hzu_error(err, HZ_ERR_INPUT, "static: need ftol > 0 and max_iter >= 1");
  int nd = m->ndof, rc = 0;
  solve_ctx c;
  memset(&c, 0, sizeof c);
  c.m = m;
  c.d = d;
  hzl_points_setup(m, &o->point, &c.pts);
  r.ref_dof = c.pts.ref;
  r.samples = c.pts.n;
  r.window = c.pts.window;
  c.idx = malloc((size_t)nd * sizeof *c.idx);
  c.y = calloc((size_t)m->nstate, sizeof *c.y);
  c.yk = calloc((size_t)m->nstate, sizeof *c.yk);
  c.fmean = calloc((size_t)nd, sizeof *c.fmean);
  c.Kq = calloc((size_t)nd * nd, sizeof *c.Kq);
  c.shift = calloc((size_t)nd, sizeof *c.shift);
  c.car_of = malloc((size_t)nd * sizeof *c.car_of);
  int* held = calloc((size_t)nd, sizeof *held);
  SUNContext ctx = NULL;
  N_Vector u = NULL, us = NULL, fs = NULL;
  SUNMatrix J = NULL;
  SUNLinearSolver LS = NULL;
  void* kmem = NULL;
  double* uinit = NULL; /* the unknowns at the initial state */
  if (!c.idx || !c.y || !c.yk || !c.fmean || !c.Kq || !c.shift || !c.car_of || !held) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  if (c.pts.ncar_wanted > HZL_MAX_CARRIED) {
    rc = hzu_error(err, HZ_ERR_INPUT,
                   "static: %d bodies ride on carriers, the operating point handles at most %d",
                   c.pts.ncar_wanted, HZL_MAX_CARRIED);
    goto done;
  }
  for (int j = 0; j < nd; j++) c.car_of[j] = -1;
  for (int i = 0; i < c.pts.ncar; i++) c.car_of[c.pts.car_x[i]] = c.car_of[c.pts.car_y[i]] = i;
  hz_initial_state(m, c.y);
  /* DOFs held at a prescribed speed fix the free rotation themselves: their angles stay, their
   * equations give the constraint's multiplier (the drive torque) afterwards */
  int nheld = m->ncon ? hzl_held_dofs(m, d, c.y, held, err) : 0;
  if (nheld < 0) {
    rc = err->code;
    goto done;
  }
  if (nheld) {
    if (hz_assemble_forces(m, d, c.pts.t, c.y)) {
      rc = hzu_error(err, HZ_ERR_SOLVER, "static: a force is not finite at the initial state");
      goto done;
    }
    double vmax = 0;
    for (int j = 0; j < nd; j++) vmax = fmax(vmax, fabs(m->v0[j]));
    for (int k = 0; k < m->ncon; k++)
      if (fabs(d->g[k]) > 1e-9 * (1.0 + vmax)) {
        int e = 0;
        while (e + 1 < m->nelem &&
               !(k >= m->elem_conadr[e] && k < m->elem_conadr[e] + m->elem_connum[e]))
          e++;
        rc =
            hzu_error(err, HZ_ERR_INPUT,
                      "static: constraint '%s' (%s) is not met by the initial velocities (residual "
                      "%.6g): give the DOF its prescribed speed with initial{vel=}",
                      m->elem_name[e], m->elem_src[e], d->g[k]);
        goto done;
      }
    r.ref_dof = -1;
    for (int j = 0; j < nd && r.ref_dof < 0; j++)
      if (held[j]) r.ref_dof = j;
  }
  for (int j = 0; j < nd; j++)
    if (nheld ? !held[j] : j != c.pts.ref) c.idx[c.n++] = j;
  /* the shift: the mass times (2 pi 1 Hz)^2, far below any stiffness a machine runs on */
  for (int j = 0; j < nd; j++) c.shift[j] = m->dof_mass[j] * 4 * M_PI * M_PI;
  /* a carried body's centripetal term m w^2 acts as a negative stiffness: where no contact holds
   * it yet (a bearing's clearance) the Newton step would pull it inwards, away from the contact
   * that balances it; the shift outweighs it */
  for (int i = 0; i < c.pts.ncar; i++) {
    double w2 = c.pts.car_w[i] * c.pts.car_w[i];
    c.shift[c.pts.car_x[i]] += 2.0 * m->dof_mass[c.pts.car_x[i]] * w2;
    c.shift[c.pts.car_y[i]] += 2.0 * m->dof_mass[c.pts.car_y[i]] * w2;
  }
  if (mean_forces(m, d, &c.pts, c.y, c.yk, c.fmean)) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "static: a force is not finite at the initial state");
    goto done;
  }
  double load = fmax(load_scale(m, d, &c), 0.0);
  r.load_scale = load > 0 ? load : 1.0;
  if (c.n == 0) goto check;
  c.max_work = static_work_budget();
  {
    double est = STATIC_PASSES * (double)c.pts.n * m->nelem;
    if (est > c.max_work) {
      rc = hzu_error(err, HZ_ERR_INPUT,
                     "static: %d samples of %d elements ask for about %.3g element evaluations, "
                     "above the budget of %.3g (raise it with %s, millions, or use fewer "
                     "--samples)",
                     c.pts.n, m->nelem, est, c.max_work, STATIC_WORK_ENV);
      goto done;
    }
  }
  if (HZ_SUNCONTEXT_CREATE(&ctx)) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "static: SUNContext_Create failed");
    goto done;
  }
  u = N_VNew_Serial(c.n, ctx);
  us = N_VNew_Serial(c.n, ctx);
  fs = N_VNew_Serial(c.n, ctx);
  J = SUNDenseMatrix(c.n, c.n, ctx);
  LS = J ? SUNLinSol_Dense(u, J, ctx) : NULL;
  kmem = KINCreate(ctx);
  if (!u || !us || !fs || !J || !LS || !kmem) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  double* ua = N_VGetArrayPointer(u);
  double* usa = N_VGetArrayPointer(us);
  for (int i = 0; i < c.n; i++) {
    ua[i] = c.y[c.idx[i]];
    /* a micron, a milliradian: the sizes of deflections and twists */
    usa[i] = m->dof_kind[c.idx[i]] == HZE_ANGLE ? 1e3 : 1e6;
  }
  N_VConst(1.0 / r.load_scale, fs);
  HZ_SILENCE_KIN(kmem, ctx);
  if (KINInit(kmem, kin_f, u) || KINSetUserData(kmem, &c) || KINSetLinearSolver(kmem, LS, J) ||
      KINSetJacFn(kmem, kin_jac) || KINSetFuncNormTol(kmem, o->ftol) ||
      KINSetScaledStepTol(kmem, 1e-15) || KINSetNumMaxIters(kmem, o->max_iter) ||
      KINSetMaxSetupCalls(kmem, 1) || KINSetMaxNewtonStep(kmem, 1e6)) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "static: KINSOL setup failed");
    goto done;
  }
  uinit = malloc((size_t)c.n * sizeof *uinit);
  if (!uinit) {
    rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
    goto done;
  }
  memcpy(uinit, ua, (size_t)c.n * sizeof *uinit);
  int nc = o->coarse_samples;
  if (nc > 0 && c.pts.n >= 4 * nc) {
    /* A coarse start: the same equations over nc configurations of the same window, at a
     * fraction of the cost per iteration, carry the Newton iteration through the contacts'
     * closing from the unloaded start; the full solve then begins near its root and needs a few
     * iterations.  Its root is the full solve's alone (the coarse one only starts it), and the
     * whole is deterministic.  Should the coarse solve fail, the full one starts from scratch. */
    hzl_points fine = c.pts;
    c.pts.n = nc;
    c.pts.dtau = fine.window / nc;
    N_Vector u0 = N_VClone(u);
    if (!u0) {
      rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
      goto done;
    }
    N_VScale(1.0, u, u0);
    int cflag = KINSol(kmem, u, KIN_LINESEARCH, us, fs);
    long cni = 0;
    KINGetNumNonlinSolvIters(kmem, &cni);
    r.coarse_iterations = (int)cni;
    c.pts = fine;
    if (c.failed >= 2) goto budget;
    if (cflag < 0 || c.failed) {
      N_VScale(1.0, u0, u);
      c.failed = 0;
      r.coarse_iterations = -r.coarse_iterations;
    }
    N_VDestroy(u0);
  }
  int flag = KINSol(kmem, u, KIN_LINESEARCH, us, fs);
  long nni = 0;
  KINGetNumNonlinSolvIters(kmem, &nni);
  r.iterations = (int)nni;
  set_unknowns(&c, ua);
  if (c.failed >= 2) goto budget;
  if (c.failed) {
    rc = hzu_error(err, HZ_ERR_SOLVER, "static: a force became non-finite during the iteration");
    goto done;
  }
  if (mean_forces(m, d, &c.pts, c.y, c.yk, c.fmean)) flag = KIN_SYSFUNC_FAIL;
  /* the scale at the solution: the loads the contacts carry once they are closed */
  r.load_scale = fmax(r.load_scale, load_scale(m, d, &c));
  double resid = 0;
  for (int i = 0; i < c.n; i++) resid = fmax(resid, fabs(c.fmean[c.idx[i]]));
  /* a stalled line search on forces with steps in them (a rectangular defect crossing a sample)
   * is accepted when the mean force left is at the level those steps allow */
  if (flag < 0 && flag != KIN_SYSFUNC_FAIL && resid <= 1e-7 * r.load_scale) flag = KIN_SUCCESS;
  if (flag < 0) {
    /* Newton's line search stalled: the continuation from the start, on the coarse samples
     * first as above, then on all of them */
    int cflag = 0;
    double tol = o->ftol * r.load_scale;
    memcpy(ua, uinit, (size_t)c.n * sizeof *ua);
    if (nc > 0 && c.pts.n >= 4 * nc) {
      hzl_points fine = c.pts;
      c.pts.n = nc;
      c.pts.dtau = fine.window / nc;
      cflag = continuation(&c, ua, usa, tol, o->max_iter, &r.continuation_iterations);
      c.pts = fine;
      if (cflag) memcpy(ua, uinit, (size_t)c.n * sizeof *ua);
    }
    if (cflag >= 0)
      cflag = continuation(&c, ua, usa, tol, o->max_iter, &r.continuation_iterations);
    if (c.failed >= 2) goto budget;
    if (cflag < 0) {
      rc = hzu_error(err, HZ_ERR_MEMORY, "out of memory");
      goto done;
    }
    set_unknowns(&c, ua);
    if (mean_forces(m, d, &c.pts, c.y, c.yk, c.fmean)) {
      rc = hzu_error(err, HZ_ERR_SOLVER, "static: a force is not finite after the continuation");
      goto done;
    }
    r.load_scale = fmax(r.load_scale, load_scale(m, d, &c));
    resid = 0;
    for (int i = 0; i < c.n; i++) resid = fmax(resid, fabs(c.fmean[c.idx[i]]));
    if (!cflag || resid <= 1e-7 * r.load_scale) flag = KIN_SUCCESS;
  }
  if (flag < 0) {
    explain_singular(&c, err);
    if (!err->code) {
      int worst = 0;
      for (int i = 0; i < c.n; i++)
        if (fabs(c.fmean[c.idx[i]]) > fabs(c.fmean[c.idx[worst]])) worst = i;
      hzu_error(err, HZ_ERR_SOLVER,
                "static: no equilibrium found (KINSOL flag %d after %ld iterations, then %d "
                "continuation steps): a mean force of %.6g is left on '%s' (load scale %.6g)",
                flag, nni, r.continuation_iterations, c.fmean[c.idx[worst]],
                m->dof_name[c.idx[worst]], r.load_scale);
    }
    rc = err->code;
    goto done;
  }
check:
  if (c.n == 0) mean_forces(m, d, &c.pts, c.y, c.yk, c.fmean);
  r.residual = 0;
  for (int i = 0; i < c.n; i++) r.residual = fmax(r.residual, fabs(c.fmean[c.idx[i]]));
  if (r.residual > fmax(1e3 * o->ftol, 1e-7) * r.load_scale) {
    explain_singular(&c, err);
    if (!err->code)
      hzu_error(err, HZ_ERR_SOLVER,
                "static: no equilibrium found: a mean force of %.6g remains after %d iterations",
                r.residual, r.iterations);
    rc = err->code;
    goto done;
  }
  if (c.pts.ref >= 0 && !nheld) {
    r.net_load = c.fmean[c.pts.ref];
    if (fabs(r.net_load) > 1e-6 * r.load_scale) {
      char names[512];
      describe(m, m->v0, NULL, nd, names, sizeof names);
      rc = hzu_error(err, HZ_ERR_SOLVER,
                     "static: no equilibrium at the nominal speeds: the free rotation of %s "
                     "carries a net torque of %.6g N*m (referred to '%s'): drive and load do not "
                     "balance",
                     names, r.net_load, m->dof_name[c.pts.ref]);
      goto done;
    }
  }
  for (int j = 0; j < nd; j++) {
    y[j] = c.y[j];
    y[nd + j] = m->v0[j];
  }
  for (int k = 0; k < m->ncon; k++) y[m->lamadr + k] = 0.0;
  /* the multipliers: each holds its DOF against the mean force the elements leave on it */
  for (int e = 0; e < m->nelem && nheld; e++) {
    int nk = m->elem_connum[e], nl = m->elem_locnum[e], adr = m->elem_locadr[e];
    if (!nk) continue;
    element_jacobian(m, d, e, c.pts.t, c.y);
    for (int k = 0; k < nk; k++)
      for (int a = 0; a < nl; a++)
        if (d->jgv[k * nl + a] != 0.0 && d->jl[a * nk + k] != 0.0)
          y[m->lamadr + m->elem_conadr[e] + k] = -c.fmean[m->loc_dof[adr + a]] / d->jl[a * nk + k];
  }
  goto done;
budget:
  if (c.failed == 3) {
    rc = hzu_error(err, HZ_ERR_CANCELLED, "static: cancelled");
    goto done;
  }
  rc = hzu_error(err, HZ_ERR_SOLVER,
                 "static: no equilibrium within the work budget of %.3g element evaluations (%d "
                 "samples of %d elements; raise it with %s, millions, or use fewer --samples)",
                 c.max_work, c.pts.n, m->nelem, STATIC_WORK_ENV);
done:
  if (rep) *rep = r;
  if (kmem) KINFree(&kmem);
  if (LS) SUNLinSolFree(LS);
  if (J) SUNMatDestroy(J);
  if (u) N_VDestroy(u);
  if (us) N_VDestroy(us);
  if (fs) N_VDestroy(fs);
  if (ctx) SUNContext_Free(&ctx);
  free(c.idx);
  free(c.y);
  free(c.yk);
  free(c.fmean);
  free(c.Kq);
  free(c.shift);
  free(c.car_of);
  free(uinit);
  free(held);
  return rc;
}

int hz_point_outputs(const hz_model* m, hz_data* d, const hz_point_options* o, const double* y,
                     double* out, hz_error* err) {
  hzl_points p;
  hzl_points_setup(m, o, &p);
  double* yk = calloc((size_t)m->nstate, sizeof *yk);
  if (!yk) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  memset(out, 0, (size_t)m->nout * sizeof *out);
  for (int k = 0; k < p.n; k++) {
    hzl_point_state(m, &p, k, y, yk);
    double t = p.t + p.tau0 + k * p.dtau;
    for (int e = 0; e < m->nelem; e++) {
      if (!m->elem_type[e]->outputs || !m->elem_outnum[e]) continue;
      hze_eval ev;
      hz_gather(m, d, e, t, yk, &ev);
      m->elem_type[e]->outputs(m->elem_impl[e], &ev, d->eout + m->elem_outadr[e]);
    }
    for (int i = 0; i < m->nout; i++) out[i] += d->eout[i] / p.n;
  }
  free(yk);
  return 0;
}
