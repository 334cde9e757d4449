/*
 * gear_mesh.h — what the gear_mesh element exposes beyond the element API: its stiffness
 * table (for `hertz tvms`) and the tooth-compliance routines (for the tests that check them
 * against a direct beam integration).
 */
#ifndef HZG_GEAR_MESH_H
#define HZG_GEAR_MESH_H

/* One gear's involute geometry (physics.md 2.1, 2.4). */
typedef struct hzg_tooth {
  int z;
  double r, rb, ra, rf, rint;  /* pitch, base, addendum, root, bore radius */
  double alpha2;               /* half tooth angle on the base circle */
  double thetaf, hf;           /* fillet: root half angle, Rf / r_int */
} hzg_tooth;

/* A spall on one tooth (physics.md 2.7): across the face Ws, depth h, along the profile between
 * arc lengths s0 and s1 from the base circle. */
typedef struct hzg_spall {
  double ws, h, s0, s1;
  int exact; /* 1: exact reduced section; 0: the reference paper's (no offset terms) */
} hzg_spall;

typedef struct hzg_compliance {
  double bending, shear, axial, fillet; /* 1/k of each, m/N */
} hzg_compliance;

/* Compliances of one tooth with the contact at profile parameter alpha1 (physics.md 2.2-2.4).
 * spall may be NULL.  fillet: 0 none, 1 Sainsot.  Returns 0, or -1 if a spalled section has no
 * area left. */
int hzg_tooth_compliance(const hzg_tooth* t, double alpha1, double E, double nu, double W,
                        const hzg_spall* spall, int fillet, hzg_compliance* out);

/* Compliances of a ring (internal) tooth loaded at radius rc on its involute (physics.md 13.4);
 * t->ra and t->rf are the ring's tip (inside) and root (outside) radii.  0, or -1 (spall too deep). */
int hzg_ring_tooth_compliance(const hzg_tooth* t, double rc, double E, double nu, double W,
                             const hzg_spall* spall, hzg_compliance* out);

/* The mesh's table over its period, as `hertz tvms` prints it. */
typedef struct hzg_tvms {
  int n;              /* table points */
  int npair;          /* pair columns */
  const double* angle;     /* (n) pinion angle, rad */
  const double* k;         /* (n) total mesh stiffness, N/m */
  const int* pairs;        /* (n) pairs in contact */
  const double* kpair;     /* (n x npair) stiffness of the pair in its j-th mesh period */
  double period;           /* mesh period, rad of pinion rotation */
  double contact_ratio, k_mean, k_min, k_max;
  double single_periods, double_periods; /* per mesh period, healthy */
} hzg_tvms;

/* impl is a gear_mesh element's compiled data (hz_model.elem_impl). */
void hzg_gear_mesh_tvms(const void* impl, hzg_tvms* out);

#endif
