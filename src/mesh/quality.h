/* Element quality and validity of surfaces and volume meshes.
 *
 * Measures (definitions shared with ../shared/tools/meshcheck.py, see quality.c):
 *  - triangle kappa = 2 r_in / R_circ = (-a+b+c)(a-b+c)(a+b-c)/(abc)   (1 equilateral, 0 flat);
 *  - tetrahedron radius ratio eta = 3 r_in / R_circ                     (1 regular, 0 flat), of |volume|;
 *  - tetrahedron dihedral angles (degrees, the true interior angles at the six edges);
 *  - tetrahedron signed volume 6V = (b-a).((c-a)x(d-a)) with the exact sign of LmOrient3d;
 *  - prism validity: the minimum over the six corners of the corner Jacobian (meshcheck's
 *    prism_min_jacobian, exact sign by LmOrient3d); a prism is invalid when it is <= 0.
 * Statistics: count, min, mean, max, 1st percentile (linear interpolation, as numpy.percentile) and a
 * histogram with LM_QUALITY_NBINS fixed bins, for the whole mesh and per region (volumes) or per
 * surface tag (surfaces).  Nothing here is collective. */
#ifndef LUMEN_QUALITY_H
#define LUMEN_QUALITY_H

#include "lmmesh.h"

#define LM_QUALITY_NBINS 10

typedef struct {
  LmInt  n;                       /* number of values (0: the other fields are 0) */
  double min, mean, p01, max;
  double lo, hi;                  /* histogram range; bin k is [lo + k w, lo + (k+1) w), w = (hi-lo)/NBINS */
  LmInt  hist[LM_QUALITY_NBINS];  /* values below lo count in bin 0, at or above hi in the last bin */
} LmStats;

typedef struct {
  LmInt   id;                     /* region (volumes) or surface tag; -1 for the whole mesh */
  char    name[LM_TAG_NAME_LEN];  /* its name ("" when unnamed) */
  LmInt   ntri, ntet, nprism;
  LmStats kappa;                  /* triangles: kappa on [0,1] */
  LmInt   kappa_below_0_3;        /* triangles with kappa < 0.3 */
  LmStats eta;                    /* tetrahedra: radius ratio on [0,1] */
  LmStats dihedral_min;           /* tetrahedra: each one's smallest dihedral angle, degrees on [0,180] */
  LmStats dihedral_max;           /* tetrahedra: each one's largest dihedral angle, degrees on [0,180] */
  LmInt   tet_nonpositive;        /* tetrahedra with 6V <= 0 */
  LmInt   tet_negative;           /* tetrahedra with 6V < 0 */
  LmInt   tet_dihedral_below_5;   /* tetrahedra whose smallest dihedral angle is below 5 degrees */
  LmStats prism_jacobian;         /* prisms: minimum corner Jacobian divided by the product of the corner's three
                                     edge lengths (for a right prism the sine of the smallest base angle;
                                     <= 0 invalid), on [-1,1] */
  LmInt   prism_invalid;          /* prisms whose minimum corner Jacobian is <= 0 */
} LmQualityStats;

typedef struct {
  LmInt           np;             /* points of the mesh */
  LmQualityStats  all;            /* the whole mesh (for volumes: tets, prisms and the boundary triangles) */
  LmInt           ngroups;
  LmQualityStats *group;          /* per region (volumes: tets and prisms) or per tag (surfaces), ascending id */
} LmQuality;

/* Per-element measures.  Not collective. */
PETSC_EXTERN double LmTriangleKappa(const double a[3], const double b[3], const double c[3]);
PETSC_EXTERN double LmTetVolume6(const double a[3], const double b[3], const double c[3], const double d[3]);
PETSC_EXTERN double LmTetRadiusRatio(const double a[3], const double b[3], const double c[3], const double d[3]);
/* LmTetDihedralAngles - interior dihedral angles in degrees at edges ab, ac, ad, bc, bd, cd (ang[6]);
   a flat tetrahedron gets 0 or 180 degrees. */
PETSC_EXTERN void   LmTetDihedralAngles(const double a[3], const double b[3], const double c[3], const double d[3], double ang[6]);
/* LmPrismMinJacobian - minimum corner Jacobian of the prism p[0..5] (bottom 0,1,2, top 3,4,5 above them),
   corners as in meshcheck.py: (0,1,2,3) (1,2,0,4) (2,0,1,5) (3,5,4,0) (4,3,5,1) (5,4,3,2), each
   ((y-x)x(z-x)).(w-x) with the exact sign.  *scaled (may be NULL): the smallest of the corner values
   divided by the product of the corner's three edge lengths. */
PETSC_EXTERN double LmPrismMinJacobian(const double *const p[6], double *scaled);

/* LmSurfaceQuality / LmVolumeQuality - the statistics above.  Output: q (free with LmQualityDestroy). */
PETSC_EXTERN PetscErrorCode LmSurfaceQuality(LmSurface s, LmQuality *q);
PETSC_EXTERN PetscErrorCode LmVolumeQuality(LmVolume v, LmQuality *q);
PETSC_EXTERN PetscErrorCode LmQualityDestroy(LmQuality *q);
/* LmQualityPrint - prints q for the mesh called name, as text or (json) as one JSON object whose keys
   follow meshcheck.py's ("triangles", "kappa": {min, mean, p01, max, hist}, "kappa_below_0.3",
   "tetrahedra", "eta", "dihedral_min_deg", "dihedral_max_deg", "tet_nonpositive_volume",
   "tet_negative_volume", "tets_dihedral_below_5deg", "prisms", "prism_invalid", ...) plus "groups".
   Output on fp (e.g. PETSC_STDOUT).  Not collective. */
PETSC_EXTERN PetscErrorCode LmQualityPrint(const LmQuality *q, const char *name, PetscBool json, FILE *fp);

#endif
