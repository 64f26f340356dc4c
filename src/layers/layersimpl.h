/* Private to src/layers: the working state shared by normals.c, extrude.c and collide.c. */
#ifndef LUMEN_LAYERS_IMPL_H
#define LUMEN_LAYERS_IMPL_H

#include "lmlayers.h"
#include "predicates.h"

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
  LmInt   nreach;  /* wall vertices whose stack starts reduced by the reach bound */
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
/* rad[v] = radius of the largest ball tangent at wall vertex v along st->dir holding no wall vertex, at
   most rmax[v] (other points: rmax) */
PETSC_INTERN PetscErrorCode LmBLBallRadius(const LmBLTopo *t, const LmBLStack *st, const double *rmax, double *rad);
PETSC_INTERN PetscErrorCode LmBLLimitGradient(const LmBLTopo *t, LmBLStack *st, double slope);

/* capsmooth.c: flips and smoothing of the inner cap triangles in their planes (points with movable[] set) */
PETSC_INTERN PetscErrorCode LmBLImproveInnerCaps(const LmBLTopo *t, double *P, LmInt np, const char *movable, LmInt nt, LmInt *tri, const LmInt *tag, LmInt *nflips, LmInt *nmoved, double *kmin0, double *kmin1);

/* Orientation of (a,b,c,d): six times the signed volume with an exact sign (lmmesh.h convention). */
static inline double LmBLOrient3d(const double *a, const double *b, const double *c, const double *d) { return LmOrient3d(a, b, c, d); }

#endif
