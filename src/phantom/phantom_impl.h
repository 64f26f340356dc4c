/* Private data of src/phantom (not installed; use lmphantom.h). */
#ifndef LUMEN_PHANTOM_IMPL_H
#define LUMEN_PHANTOM_IMPL_H

#include "lmphantom.h"
#include <stdint.h>

/* A primitive: a round cone from a (radius ra) to b (radius rb) -- a sphere when a == b -- optionally
   cut by up to two half-spaces {(x - capq).capn <= 0} (flat vessel ends). */
typedef struct {
  double a[3], b[3], ra, rb;
  double ab[3], il2;     /* b - a and 1/|b-a|^2 (0 for a sphere) */
  int    ncap;
  double capq[2][3], capn[2][3];
} LmPhPrim;

/* A group (one vessel or a sac): the hard minimum of its primitives [first, first+n), blended into the
   union of the previous groups with a polynomial smooth minimum of width blend (0: hard union). */
typedef struct {
  int    first, n;
  double blend;
  double jc[3], jr0, jr1; /* if jr1 > 0 the blend fades from full within jr0 of jc to none beyond jr1 */
} LmPhGroup;

struct _p_LmPhantomModel {
  int          nprim, primcap, ngroup, groupcap;
  LmPhPrim    *prim;
  LmPhGroup   *group;
  int          nends;
  LmPhantomEnd end[8];
  double       lipschitz;  /* bound on |grad phi| */
  double       maxblend;
  double       bbox[6];    /* box containing every primitive (with its radius) */
};

/* A vessel's control polyline: points x,y,z and radius r (mm). */
typedef struct {
  double x[3], r;
} LmPhCtrl;

/* End kinds of a vessel. */
typedef enum { LM_PH_END_BURIED, LM_PH_END_OPEN } LmPhEndKind;

/* centerline.c: samples a Catmull-Rom spline through the control points at step ds and appends the
   vessel as one group of round cones.  An open end is cut by the plane through the end point,
   perpendicular to the end tangent, moved outwards by ext (the tube is extended straight up to the
   plane); it is recorded in m->end[].  A buried end is round (it lies inside another vessel). */
PetscErrorCode LmPhModelAddVessel(LmPhantomModel m, int nctrl, const LmPhCtrl *ctrl, double blend, LmPhEndKind start, LmPhEndKind finish, double ext, double ds);
/* centerline.c: make the blend of the last group local to the junction at jc (full within r0, none beyond r1). */
void           LmPhModelLocalBlend(LmPhantomModel m, const double jc[3], double r0, double r1);
/* centerline.c: a sphere as its own group (an aneurysm sac). */
PetscErrorCode LmPhModelAddSphere(LmPhantomModel m, const double c[3], double r, double blend);
/* implicit.c */
PetscErrorCode LmPhModelNew(LmPhantomModel *m);
PetscErrorCode LmPhModelAddPrim(LmPhantomModel m, const double a[3], double ra, const double b[3], double rb);
PetscErrorCode LmPhModelFinish(LmPhantomModel m);
double         LmPhPrimEval(const LmPhPrim *p, const double x[3]);
/* phi at x using only the primitives in cand[0..ncand) (sorted ascending; all when cand == NULL). */
double         LmPhModelEvalList(LmPhantomModel m, const int *cand, int ncand, const double x[3]);
/* noise.c: smooth value noise in [-1, 1] with feature size cell (mm), deterministic for seed. */
double         LmPhNoise(const double x[3], double cell, uint64_t seed);
/* noise.c: the same noise at the n^3 grid nodes o + h (base + (i, j, k)) (i fastest), times amp, added
   to out; the lattice values of the block are hashed once. */
PetscErrorCode LmPhNoiseBlock(const double o[3], double h, const PetscInt base[3], int n, double cell, uint64_t seed, double amp, double *out);
/* voxelize.c: samples model + noise on the grid and extracts the iso-surface (closed, outward). */
PetscErrorCode LmPhVoxelize(LmPhantomModel m, const LmPhantomOptions *o, double h, LmSurface s, LmPhantomInfo *info);
/* clip.c: cuts s by the plane of each open end (within the end's tube: radius r + 2.5 h + noise, from
   r + 3 h behind the plane to ext + 3 h beyond), dropping the outer part. */
PetscErrorCode LmPhClipEnds(LmSurface s, const LmPhantomEnd *ends, int nends, double h, double ext, double noise);
/* components.c: keeps the largest vertex-connected piece; output the number of triangles dropped. */
PetscErrorCode LmPhKeepLargestComponent(LmSurface s, PetscInt *ndropped);
/* the phantoms: arch.c, pipe.c, bifurcation.c, aneurysm.c; h = spacing (mm, after scale). */
PetscErrorCode LmPhBuildArch(const LmPhantomOptions *o, double h, LmPhantomModel m);
PetscErrorCode LmPhBuildPipe(const LmPhantomOptions *o, double h, LmPhantomModel m);
PetscErrorCode LmPhBuildBifurcation(const LmPhantomOptions *o, double h, LmPhantomModel m);
PetscErrorCode LmPhBuildAneurysm(const LmPhantomOptions *o, double h, LmPhantomModel m);
/* pipe.c: the analytic structured cylinder (exact radius), open or capped. */
PetscErrorCode LmPhExactPipe(const LmPhantomOptions *o, double h, LmSurface s, LmPhantomInfo *info);

/* phantom.c: the extension of open ends beyond their cut plane (0 when closed) */
double         LmPhEndExtension(const LmPhantomOptions *o, double h);
/* phantom.c: scale the control points and add the vessel (LmPhModelAddVessel with o's scale) */
PetscErrorCode LmPhAddScaledVessel(LmPhantomModel m, const LmPhantomOptions *o, double h, int n, const LmPhCtrl *c, double blend, LmPhEndKind start, LmPhEndKind finish);

static inline double LmPhClamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

#endif
