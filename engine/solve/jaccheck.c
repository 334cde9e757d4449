/*
 * jaccheck.c — the analytic Jacobian against central finite differences.
 *
 * Unconstrained models are checked on d(hz_rhs)/dy, what CVODE uses; constrained models on the
 * residual's dr/dy (cj = 0), what IDA uses.  Two numbers come out: the worst relative difference
 * over the entries that matter in their row, and the count of finite-difference entries that fall
 * outside the declared pattern — a missing declaration, which KLU would silently drop.
 *
 * Columns are perturbed in Curtis–Powell–Reid groups (no two columns of a group share a row of
 * the declared pattern), so the check costs a few dozen evaluations whatever the model's size.
 * An undeclared entry either moves a row that no column of its group declares, or adds to a
 * declared entry of the same row and shows as a mismatch there; either way the group's columns
 * are then probed one by one, so a failing check names the same entries as a column-by-column
 * check would.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

static int eval(const hz_model* m, hz_data* d, double t, const double* y, const double* yp,
                double* out) {
  return m->ncon ? hz_residual(m, d, t, y, yp, out) : hz_rhs(m, d, t, y, out);
}

/* Curtis–Powell–Reid grouping: columns that share no row of the declared pattern are perturbed
 * together, so one pair of evaluations serves the whole group.  Greedy, in column order: a
 * column takes the lowest group that none of its row-neighbours holds.  For the banded, locally
 * coupled patterns of machine models the group count stays at a few dozen whatever the size, so
 * the check costs O(groups · n) rather than O(n²).  Returns the number of groups, -1 on
 * allocation failure; group[c] (n) receives each column's group. */
static int colour_columns(const hz_model* m, int* group) {
  int n = m->nstate, nnz = m->nnz, ng = 0, rc = -1;
  int* rowptr = calloc((size_t)n + 1, sizeof *rowptr); /* the pattern's transpose, CSR */
  int* rowcol = malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *rowcol);
  int* fill = malloc((size_t)(n > 0 ? n : 1) * sizeof *fill);
  int* taken = malloc((size_t)(n > 0 ? n : 1) * sizeof *taken); /* taken[g] == c: g is barred */
  if (!rowptr || !rowcol || !fill || !taken) goto done;
  for (int s = 0; s < nnz; s++) rowptr[m->rowval[s] + 1]++;
  for (int r = 0; r < n; r++) rowptr[r + 1] += rowptr[r];
  memcpy(fill, rowptr, (size_t)n * sizeof *fill);
  for (int c = 0; c < n; c++)
    for (int s = m->colptr[c]; s < m->colptr[c + 1]; s++) rowcol[fill[m->rowval[s]]++] = c;
  for (int c = 0; c < n; c++) taken[c] = -1, group[c] = -1;
  for (int c = 0; c < n; c++) {
    for (int s = m->colptr[c]; s < m->colptr[c + 1]; s++) {
      int r = m->rowval[s];
      for (int k = rowptr[r]; k < rowptr[r + 1]; k++)
        if (group[rowcol[k]] >= 0) taken[group[rowcol[k]]] = c;
    }
    int g = 0;
    while (taken[g] == c) g++;
    group[c] = g;
    if (g + 1 > ng) ng = g + 1;
  }
  rc = ng;
done:
  free(rowptr);
  free(rowcol);
  free(fill);
  free(taken);
  return rc;
}

/* The finite-difference step of column c.  Displacements by a fixed fraction of their scale
 * (0.1 nm): what the forces respond to is a deflection of microns, not the body's position, which
 * for a planet on its carrier is of the carrier radius (a step relative to that would span the
 * Hertzian deflections); only positions beyond 1 cm widen it, against round-off.  Angles
 * absolutely (their magnitude grows with rotation); velocities relatively, since forces are
 * nearly linear in them and a larger step only cuts round-off. */
static double fd_step(const hz_model* m, const double* y0, int c) {
  hz_state_kind kind = hz_state_kind_of(m, c);
  double sc = kind == HZ_KIND_ELEMENT ? m->z_scale[c - m->zadr] : hz_atol_scale(kind);
  if (kind == HZ_KIND_DISPLACEMENT) return fmax(1e-4 * sc, 1e-8 * fabs(y0[c]));
  int vel = kind == HZ_KIND_VELOCITY || kind == HZ_KIND_ANGULAR_VELOCITY;
  return 1e-6 * (kind == HZ_KIND_ANGLE ? sc : fmax(fabs(y0[c]), vel ? 10 * sc : sc));
}

typedef struct check_ws {
  const hz_model* m;
  hz_data* d;
  double t;
  const double* y0;
  const double* vals;             /* (nnz) the analytic Jacobian */
  const double* absvals;          /* (nnz) the summed magnitudes of its element contributions */
  const double* rowmax;           /* (nstate) largest analytic entry of each row */
  const double* h;                /* (nstate) each column's step */
  double *y, *yp, *fp, *fm, *col; /* (nstate) */
  double *mag, *fd1, *fd2, *fd0;  /* (nstate) a column's scales, its differences at h, STEP_RATIO h
                                     and (kinks) h / STEP_RATIO */
  unsigned char* in;              /* (nstate) */
  double noise; /* entries below this (1e-10 of the Jacobian's largest) are round-off */
} check_ws;

static void note_worst(hz_jac_report* rep, double rel, int r, int c, double an, double fd) {
  if (rel > rep->worst_rel) {
    rep->worst_rel = rel;
    rep->worst_row = r;
    rep->worst_col = c;
    rep->worst_analytic = an;
    rep->worst_fd = fd;
  }
}

static void note_missing(hz_jac_report* rep, int r, int c, double fd) {
  if (!rep->missing || fabs(fd) > fabs(rep->missing_value)) {
    rep->missing_row = r;
    rep->missing_col = c;
    rep->missing_value = fd;
  }
  rep->missing++;
}

static int entry_by_elements(const hz_model* m, hz_data* d, double t, double* y, int row, int col,
                             double* an, double* fd, int* jumps);

/* An entry that no difference matches may still be right where the force is not smooth: at a
 * Hertzian contact exactly at its edge (delta = 0) the force goes as delta^1.5 (a roller's as
 * delta^(10/9)), whose derivative there is 0, while a central difference of step h gives
 * L + C h^p with L = 0 and p = 0.5 (1/9), far from L at any step the arithmetic allows.  So the
 * column is differenced once more at h / STEP_RATIO; when the three differences close in on a
 * limit geometrically (each reduction of the step shrinking the change by CONVERGE_FACTOR or
 * more), the limit L (Aitken's extrapolation) is what the analytic entry is compared with.  A
 * smooth force's differences differ by truncation only and extrapolate to themselves, so a wrong
 * entry stays wrong. */
#define CONVERGE_FACTOR 1.4

/* A group's differences above this, or a row that moves though no column of the group declares
 * it, send the group back column by column; a column's entry above it is checked element by
 * element. */
#define REPROBE_REL 1e-4

/* The second step of a column probed on its own, as a multiple of the first.  A central
 * difference errs by round-off at small steps (a deflection is a difference of lengths and angles
 * much larger than the step) and by truncation at large ones; an analytic entry that is wrong
 * differs at both, so an entry passes when either step agrees with it. */
#define STEP_RATIO 100.0

/* column c's central difference with step h into out (nstate) */
static int column_fd(check_ws* w, int c, double h, double* out) {
  const hz_model* m = w->m;
  w->y[c] = w->y0[c] + h;
  if (eval(m, w->d, w->t, w->y, w->yp, w->fp)) return -1;
  w->y[c] = w->y0[c] - h;
  if (eval(m, w->d, w->t, w->y, w->yp, w->fm)) return -1;
  w->y[c] = w->y0[c];
  for (int r = 0; r < m->nstate; r++) out[r] = (w->fp[r] - w->fm[r]) / (2 * h);
  return 0;
}

/* The relative difference of an entry: against the larger of the two values and of the summed
 * magnitudes of its element contributions (contributions that cancel leave a sum near zero,
 * which the difference's round-off must not be measured against). */
static double rel_diff(double fd, double an, double scale) {
  double big = fmax(fmax(fabs(fd), fabs(an)), scale);
  return big > 0 ? fabs(fd - an) / big : 0.0;
}

/* The limit of entry (r, c)'s central differences at the steps h / STEP_RATIO, h and
 * STEP_RATIO h into *lim and their order p (error ~ h^p) into *order when they converge
 * geometrically; returns 0 when they do not.  The column's difference at h / STEP_RATIO is taken
 * once, on demand (*have). */
static int extrapolate(check_ws* w, int r, int c, int* have, double* lim, double* order) {
  if (!*have) {
    if (column_fd(w, c, w->h[c] / STEP_RATIO, w->fd0)) return 0;
    *have = 1;
  }
  double d1 = w->fd1[r] - w->fd0[r], d2 = w->fd2[r] - w->fd1[r];
  if (!(d1 * d2 > 0) || !(CONVERGE_FACTOR * fabs(d1) < fabs(d2))) return 0;
  double q = d1 / d2; /* STEP_RATIO^-p */
  *order = -log(q) / log(STEP_RATIO);
  *lim = w->fd0[r] - d1 * q / (1.0 - q); /* the rest of the geometric series past fd0 */
  return 1;
}

/* One column on its own, at two steps: every row compared, the undeclared ones counted. */
static int probe_column(check_ws* w, int c, hz_jac_report* rep) {
  const hz_model* m = w->m;
  int n = m->nstate, have_fd0 = 0;
  if (column_fd(w, c, w->h[c], w->fd1) || column_fd(w, c, STEP_RATIO * w->h[c], w->fd2)) return -1;
  for (int s = m->colptr[c]; s < m->colptr[c + 1]; s++) {
    w->col[m->rowval[s]] = w->vals[s];
    w->mag[m->rowval[s]] = w->absvals[s];
    w->in[m->rowval[s]] = 1;
  }
  for (int r = 0; r < n; r++) {
    double fd = w->fd1[r], an = w->col[r];
    double floor = fmax(1e-7 * w->rowmax[r], w->noise);
    if (!w->in[r]) {
      if (fabs(fd) > floor && fabs(fd) > 1e-9) note_missing(rep, r, c, fd);
      continue;
    }
    double big = fmax(fmax(fabs(fd), fabs(an)), w->mag[r]);
    if (big <= floor || big < 1e-300) continue;
    double rel = rel_diff(fd, an, w->mag[r]), rel2 = rel_diff(w->fd2[r], an, w->mag[r]);
    if (rel2 < rel) rel = rel2, fd = w->fd2[r];
    double an_e, fd_e; /* element by element, each at the difference that suits it */
    int jumps = 0;
    if (rel > REPROBE_REL && !entry_by_elements(m, w->d, w->t, w->y, r, c, &an_e, &fd_e, &jumps)) {
      double rel_e = rel_diff(fd_e, an_e, w->mag[r]);
      if (fmax(fabs(fd_e), fabs(an_e)) <= w->noise) rel_e = 0.0;
      if (rel_e < rel) {
        rel = rel_e, fd = fd_e;
        if (jumps && rel <= REPROBE_REL) { /* a slope jump, the analytic entry one of its sides */
          if (!rep->slow || 1.0 < rep->slow_order)
            rep->slow_row = r, rep->slow_col = c, rep->slow_order = 1.0;
          rep->slow++;
          rep->one_sided++;
        }
      }
    }
    double lim, order;
    if (rel > REPROBE_REL && extrapolate(w, r, c, &have_fd0, &lim, &order)) {
      double rel_l = fabs(lim - an) / fmax(fmax(fabs(w->fd0[r]), fabs(an)), fmax(fabs(lim), w->mag[r]));
      if (rel_l < rel) {
        rel = rel_l, fd = lim;
        if (rel <= REPROBE_REL) { /* a kink, and the analytic entry is its limit */
          if (!rep->slow || order < rep->slow_order)
            rep->slow_row = r, rep->slow_col = c, rep->slow_order = order;
          rep->slow++;
        }
      }
    }
    note_worst(rep, rel, r, c, an, fd);
  }
  for (int s = m->colptr[c]; s < m->colptr[c + 1]; s++) {
    w->col[m->rowval[s]] = 0.0;
    w->mag[m->rowval[s]] = 0.0;
    w->in[m->rowval[s]] = 0;
  }
  return 0;
}

int hz_jac_check(const hz_model* m, hz_data* d, double t, const double* y0, hz_jac_report* rep) {
  int n = m->nstate;
  memset(rep, 0, sizeof *rep);
  rep->worst_row = rep->worst_col = rep->missing_row = rep->missing_col = -1;
  rep->slow_row = rep->slow_col = -1;
  size_t nn = (size_t)(n > 0 ? n : 1);
  double* vals = calloc((size_t)(m->nnz > 0 ? m->nnz : 1), sizeof *vals);
  double* absvals = calloc((size_t)(m->nnz > 0 ? m->nnz : 1), sizeof *absvals);
  double* mag = calloc(nn, sizeof *mag);
  double* fd1 = malloc(nn * sizeof *fd1);
  double* fd2 = malloc(nn * sizeof *fd2);
  double* fd0 = malloc(nn * sizeof *fd0);
  double* y = malloc(nn * sizeof *y);
  double* yp = calloc(nn, sizeof *yp);
  double* fp = malloc(nn * sizeof *fp);
  double* fm = malloc(nn * sizeof *fm);
  double* col = calloc(nn, sizeof *col);
  double* rowmax = calloc(nn, sizeof *rowmax);
  double* h = malloc(nn * sizeof *h);
  unsigned char* in = calloc(nn, 1);
  int* group = malloc(nn * sizeof *group);
  int* owner = malloc(nn * sizeof *owner); /* owner[r]: the group's column whose pattern has r */
  int* slot = malloc(nn * sizeof *slot);   /* and the CSC slot of (r, owner[r]) */
  int* members = malloc(nn * sizeof *members);
  int rc = -1;
  if (!vals || !absvals || !mag || !fd1 || !fd2 || !fd0 || !y || !yp || !fp || !fm || !col || !rowmax ||
      !h || !in || !group || !owner || !slot || !members)
    goto done;
  memcpy(y, y0, (size_t)n * sizeof *y);
  if (m->ncon ? hz_residual_jacobian(m, d, t, y, 0.0, vals) : hz_jacobian(m, d, t, y, vals))
    goto done;
  hz_jacobian_magnitude(m, d, t, y, absvals);
  for (int s = 0; s < m->nnz; s++)
    if (fabs(vals[s]) > rowmax[m->rowval[s]]) rowmax[m->rowval[s]] = fabs(vals[s]);
  for (int c = 0; c < n; c++) h[c] = fd_step(m, y0, c);
  double jmax = 0.0;
  for (int s = 0; s < m->nnz; s++) jmax = fmax(jmax, absvals[s]);
  check_ws w = {.m = m, .d = d, .t = t, .y0 = y0, .vals = vals, .absvals = absvals,
                .rowmax = rowmax, .h = h, .y = y, .yp = yp, .fp = fp, .fm = fm, .col = col,
                .mag = mag, .fd1 = fd1, .fd2 = fd2, .fd0 = fd0, .in = in, .noise = 1e-10 * jmax};
  int ngroup = colour_columns(m, group);
  if (ngroup < 0) goto done;
  rep->groups = ngroup;
  for (int r = 0; r < n; r++) owner[r] = -1;
  for (int g = 0; g < ngroup; g++) {
    int nmem = 0;
    for (int c = 0; c < n; c++)
      if (group[c] == g) members[nmem++] = c;
    for (int i = 0; i < nmem; i++) {
      int c = members[i];
      y[c] = y0[c] + h[c];
      for (int s = m->colptr[c]; s < m->colptr[c + 1]; s++)
        owner[m->rowval[s]] = c, slot[m->rowval[s]] = s;
    }
    if (eval(m, d, t, y, yp, fp)) goto done;
    for (int i = 0; i < nmem; i++) y[members[i]] = y0[members[i]] - h[members[i]];
    if (eval(m, d, t, y, yp, fm)) goto done;
    for (int i = 0; i < nmem; i++) y[members[i]] = y0[members[i]];
    hz_jac_report gr = {0};
    gr.worst_row = gr.worst_col = -1;
    int stray = 0; /* a row that moved although no column of the group declares it */
    for (int r = 0; r < n; r++) {
      double floor = fmax(1e-7 * rowmax[r], w.noise);
      if (owner[r] < 0) {
        double fd = (fp[r] - fm[r]) / (2 * h[members[0]]);
        if (fp[r] != fm[r] && fabs(fd) > floor && fabs(fd) > 1e-9) stray = 1;
        continue;
      }
      int c = owner[r];
      double fd = (fp[r] - fm[r]) / (2 * h[c]);
      double an = vals[slot[r]];
      double big = fmax(fmax(fabs(fd), fabs(an)), absvals[slot[r]]);
      if (big <= floor || big < 1e-300) continue;
      note_worst(&gr, rel_diff(fd, an, absvals[slot[r]]), r, c, an, fd);
    }
    for (int i = 0; i < nmem; i++)
      for (int s = m->colptr[members[i]]; s < m->colptr[members[i] + 1]; s++)
        owner[m->rowval[s]] = -1;
    if (stray || gr.worst_rel > REPROBE_REL) {
      for (int i = 0; i < nmem; i++)
        if (probe_column(&w, members[i], rep)) goto done;
    } else if (gr.worst_row >= 0) {
      note_worst(rep, gr.worst_rel, gr.worst_row, gr.worst_col, gr.worst_analytic, gr.worst_fd);
    }
  }
  rc = 0;
done:
  free(vals);
  free(absvals);
  free(mag);
  free(fd1);
  free(fd2);
  free(fd0);
  free(y);
  free(yp);
  free(fp);
  free(fm);
  free(col);
  free(rowmax);
  free(h);
  free(in);
  free(group);
  free(owner);
  free(slot);
  free(members);
  return rc;
}

/* ---- one entry, element by element ------------------------------------------------------ */


/* The local index of DOF j in element i among the DOFs it forces (forced) or reads, -1. */
static int local_of(const hz_model* m, int i, int j, int forced) {
  int adr = m->elem_locadr[i];
  for (int a = 0; a < m->elem_locnum[i]; a++)
    if (m->loc_dof[adr + a] == j && (!forced || m->loc_forced[adr + a])) return a;
  return -1;
}

/* Element i's local force a at y with state col moved by dy (y is restored). */
static double local_force(const hz_model* m, hz_data* d, int i, double t, double* y, int col,
                          double dy, int a) {
  double keep = y[col];
  y[col] = keep + dy;
  hze_eval ev;
  hz_gather(m, d, i, t, y, &ev);
  memset(d->lf, 0, (size_t)m->elem_locnum[i] * sizeof *d->lf);
  m->elem_type[i]->forces(m->elem_impl[i], &ev, d->lf, NULL);
  y[col] = keep;
  return d->lf[a];
}

/* Element i's share of entry (row, col) = (v' of DOF j, q or v of DOF k): the analytic value and
 * the finite difference that agrees with it best of six: central at four steps from h / STEP_RATIO
 * to STEP_RATIO^2 h, forward and backward at h.  One-sided differences are what a contact sitting
 * exactly on its edge (a deflection of 0, where the force has a kink) can be checked by: its
 * analytic Jacobian is one side's.
 * A linear contact exactly at its edge (an unloaded gear mesh: k delta on one side, 0 on the other;
 * with no backlash each side closes one flank) has a slope that jumps there: each side's forward
 * or backward differences at h and h / STEP_RATIO agree (the force is smooth on that side) while
 * the two sides differ.  Then the element may give either side's slope (Richardson's limit of its
 * one-sided differences) or the slope with its contacts open, 0, and those are candidates too,
 * *jump set.  Returns 0; 1 when the element does not take part; 2 when it has states or
 * constraints, whose blocks the entry does not show alone. */
static int element_share(const hz_model* m, hz_data* d, double t, double* y, int i, int j, int col,
                         double h, double* an, double* fd, int* jump) {
  const hze_type* ty = m->elem_type[i];
  int k = col % m->ndof, vel = col >= m->ndof;
  int a = local_of(m, i, j, 1), b = local_of(m, i, k, 0);
  if (a < 0 || b < 0 || !ty->forces) return 1;
  if (m->elem_znum[i] || m->elem_connum[i]) return 2;
  int nl = m->elem_locnum[i];
  *an = 0.0;
  if (ty->jacobian) {
    memset(d->jq, 0, (size_t)(nl * nl) * sizeof *d->jq);
    memset(d->jv, 0, (size_t)(nl * nl) * sizeof *d->jv);
    hze_jac jac = {d->jq, d->jv, NULL, NULL, NULL, NULL, NULL, NULL, NULL};
    hze_eval ev;
    hz_gather(m, d, i, t, y, &ev);
    ty->jacobian(m->elem_impl[i], &ev, &jac);
    *an = (vel ? d->jv : d->jq)[a * nl + b] * m->dof_invmass[j];
  }
  double w = m->dof_invmass[j];
  double f0 = local_force(m, d, i, t, y, col, 0.0, a);
  double fp = local_force(m, d, i, t, y, col, h, a), fm = local_force(m, d, i, t, y, col, -h, a);
  /* central differences at h / STEP_RATIO, h, STEP_RATIO h and STEP_RATIO^2 h: round-off that
   * a deflection's lever arm brings (a carried mesh's centre distance) wants the larger steps */
  double cand[6];
  int nc = 0;
  for (double st = h / STEP_RATIO; st <= STEP_RATIO * STEP_RATIO * h * 1.5; st *= STEP_RATIO) {
    double up = local_force(m, d, i, t, y, col, st, a),
           down = local_force(m, d, i, t, y, col, -st, a);
    cand[nc++] = w * (up - down) / (2 * st);
  }
  cand[nc++] = w * (fp - f0) / h;
  cand[nc++] = w * (f0 - fm) / h;
  *fd = cand[1];
  for (int c = 0; c < nc; c++)
    if (fabs(cand[c] - *an) < fabs(*fd - *an)) *fd = cand[c];
  *jump = 0;
  if (fabs(*fd - *an) > REPROBE_REL * fmax(fabs(*an), fabs(*fd))) {
    double hs = h / STEP_RATIO;
    double fw0 = w * (local_force(m, d, i, t, y, col, hs, a) - f0) / hs;
    double bw0 = w * (f0 - local_force(m, d, i, t, y, col, -hs, a)) / hs;
    double fw1 = cand[nc - 2], bw1 = cand[nc - 1];
    double big = fmax(fmax(fabs(fw0), fabs(bw0)), fmax(fabs(fw1), fabs(bw1)));
    int smooth = fabs(fw1 - fw0) <= 1e-2 * big && fabs(bw1 - bw0) <= 1e-2 * big;
    if (big > 0 && smooth && fabs(fw0 - bw0) > 1e-2 * big) {
      double side[3] = {fw0 + (fw0 - fw1) / (STEP_RATIO - 1.0),
                        bw0 + (bw0 - bw1) / (STEP_RATIO - 1.0), 0.0};
      for (int c = 0; c < 3; c++)
        if (fabs(side[c] - *an) < fabs(*fd - *an)) *fd = side[c], *jump = 1;
    }
  }
  return 0;
}

/* The entry (row, col) summed over its elements' best-agreeing differences (element_share);
 * 1 when the entry is not a force row against a DOF state, or an element of it is left out. */
static int entry_by_elements(const hz_model* m, hz_data* d, double t, double* y, int row, int col,
                             double* an, double* fd, int* jumps) {
  int nd = m->ndof;
  if (row < nd || row >= 2 * nd || col < 0 || col >= 2 * nd) return 1;
  double h = fd_step(m, y, col);
  *an = *fd = 0.0;
  for (int i = 0; i < m->nelem; i++) {
    double a1, f1;
    int jump = 0;
    int r = element_share(m, d, t, y, i, row - nd, col, h, &a1, &f1, &jump);
    *jumps += jump;
    if (r == 2) return 1; /* it couples the two but cannot be checked alone: no verdict */
    if (r) continue;
    *an += a1;
    *fd += f1;
  }
  return 0;
}

int hz_jac_blame(const hz_model* m, hz_data* d, double t, const double* y0, int row, int col,
                 hz_jac_blame_fn fn, void* user) {
  int nd = m->ndof, n = m->nstate;
  if (row < nd || row >= 2 * nd || col < 0 || col >= 2 * nd) return 0;
  double* y = malloc((size_t)n * sizeof *y);
  if (!y) return -1;
  memcpy(y, y0, (size_t)n * sizeof *y);
  double h = fd_step(m, y0, col);
  int count = 0;
  for (int i = 0; i < m->nelem; i++) {
    double an, fd;
    int jump = 0;
    if (element_share(m, d, t, y, i, row - nd, col, h, &an, &fd, &jump)) continue;
    if (an == 0.0 && fd == 0.0) continue;
    fn(user, i, an, fd);
    count++;
  }
  free(y);
  return count;
}
