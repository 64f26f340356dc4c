/* Private to src/layers: the working state shared by normals.c, extrude.c and collide.c. */
#ifndef LUMEN_LAYERS_IMPL_H
#define LUMEN_LAYERS_IMPL_H

#include "lmlayers.h"

/* vertex kinds */
#define LM_BL_UNUSED 0
#define LM_BL_WALL 1 /* only wall triangles around it */
#define LM_BL_RIM 2  /* wall and cap triangles around it */
#define LM_BL_CAP 3  /* only cap triangles around it */

typedef struct {
  LmSurface s;
  LmInt     np, nt;
  LmInt    *vt_off, *vt;   /* vertex -> incident triangles (CSR) */
  LmInt    *vv_off, *vv;   /* vertex -> neighbours along wall edges (CSR) */
  LmInt    *cv_off, *cv;   /* vertex -> neighbours along cap edges (CSR) */
  char     *kind;          /* np, LM_BL_* */
  LmInt    *vcap;          /* np: cap index of a rim/cap vertex, else -1 */
  LmInt     ncap;
  LmInt    *cap_tag;       /* ncap */
  double   *cap_n, *cap_c; /* 3*ncap: unit normal (outward) and centroid */
  double   *fn;            /* 3*nt unit outward face normals */
  double   *fa;            /* nt face areas */
  double   *elen;          /* np mean incident edge length */
  LmInt     nw;            /* wall (and rim) vertices */
  LmInt    *widx;          /* np: index among wall vertices, -1 otherwise */
} LmBLTopo;

struct _p_LmLayers {
  LmLayersOptions opt;
  LmLayersReport  rep;
};

/* a stack being extruded from the wall: sign -1 inward (fluid layer), +1 outward (wall solid) */
typedef struct {
  int     sign;
  LmInt   nl;      /* layers */
  double  growth;
  double *dir;     /* 3*np unit directions (the stack grows along +dir) */
  double *mincos;  /* np: min over wall faces of dir . (sign * face normal) */
  double *T;       /* np requested total thickness */
  double *scale;   /* np stack fraction in (0,1] */
  double *reach;   /* np: distance along dir to the surface (ray cast), +inf if none */
} LmBLStack;

PETSC_INTERN PetscErrorCode LmBLTopoBuild(LmSurface s, LmBLTopo *t);
PETSC_INTERN PetscErrorCode LmBLTopoFree(LmBLTopo *t);
PETSC_INTERN PetscErrorCode LmBLStackFree(LmBLStack *st);
/* normals.c */
PETSC_INTERN PetscErrorCode LmBLComputeDirections(const LmBLTopo *t, const LmLayersOptions *o, LmBLStack *st);
/* extrude.c */
PETSC_INTERN double         LmBLLayerOffset(const LmBLStack *st, LmInt v, LmInt k);
PETSC_INTERN PetscErrorCode LmBLComputeThickness(const LmBLTopo *t, const LmLayersOptions *o, LmBLStack *st);
/* collide.c */
PETSC_INTERN PetscErrorCode LmBLRayReach(const LmBLTopo *t, LmBLStack *st);
/* all crossing pairs: mark[t] = 1 for each triangle of one (mark may be NULL: stop at the first) */
PETSC_INTERN PetscErrorCode LmBLMarkIntersections(LmSurface s, const LmInt *base, char *mark, LmInt *npairs, LmInt *t1, LmInt *t2, double where[3]);
PETSC_INTERN PetscErrorCode LmBLLimitGradient(const LmBLTopo *t, LmBLStack *st, double slope);

/* Orientation sign of (a,b,c,d): six times the signed volume.  Plain floating point with a relative
   error filter: returns 0 when the sign is not certain at double precision. */
static inline double LmBLOrient3d(const double *a, const double *b, const double *c, const double *d)
{
  double ax = a[0] - d[0], ay = a[1] - d[1], az = a[2] - d[2];
  double bx = b[0] - d[0], by = b[1] - d[1], bz = b[2] - d[2];
  double cx = c[0] - d[0], cy = c[1] - d[1], cz = c[2] - d[2];
  double t1 = bx * cy - by * cx, t2 = by * cz - bz * cy, t3 = bz * cx - bx * cz;
  double det = az * t1 + ax * t2 + ay * t3;
  double perm = (PetscAbsReal(az) * (PetscAbsReal(bx * cy) + PetscAbsReal(by * cx)) + PetscAbsReal(ax) * (PetscAbsReal(by * cz) + PetscAbsReal(bz * cy)) + PetscAbsReal(ay) * (PetscAbsReal(bz * cx) + PetscAbsReal(bx * cz)));
  /* (a-d).((b-d)x(c-d)) = -(b-a).((c-a)x(d-a)); return lmmesh.h's sign */
  if (PetscAbsReal(det) <= 1e-14 * perm) return 0.0;
  return -det;
}

#endif
