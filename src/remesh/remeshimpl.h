/* Private interfaces between the files of the remesh stage (not installed, not public).
 * The public interface is lmremesh.h. */
#ifndef LUMEN_REMESH_IMPL_H
#define LUMEN_REMESH_IMPL_H

#include "lmremesh.h"
#include "lmsizefield.h"
#include "aabb.h"
#include <petscksp.h>
#include <petscviewer.h>

/* ---- cotmatrix.c: cotangent (P1 stiffness) and LSCM area elements (paper eq. 5) ---------------- */
/* Gradients of the three P1 shape functions of triangle (p0,p1,p2) in 3D, its area and unit normal.
   Returns 0 for a degenerate triangle (area ~ 0). */
int LmP1Gradients(const double *p0, const double *p1, const double *p2, double g[3][3], double *area, double n[3]);

/* A patch: a subset of a surface's triangles with a local vertex numbering. */
typedef struct {
  LmInt   ntri, nv;
  LmInt  *tri;     /* 3*ntri local vertex indices */
  LmInt  *gtri;    /* ntri: triangle index in the surface */
  LmInt  *gv;      /* nv: vertex index in the surface */
  double *xyz;     /* 3*nv (copy) */
  LmInt   tag;
  /* boundary loops as local vertex sequences (oriented with the triangles) */
  LmInt   nloops;
  LmInt  *loopstart; /* nloops+1 */
  LmInt  *loopv;     /* loop vertices */
} LmPatch;

PetscErrorCode LmPatchBuild(LmSurface s, LmInt ntri, const LmInt *gtri, LmPatch *p);
PetscErrorCode LmPatchFree(LmPatch *p);
/* Euler characteristic and genus (2 - chi - loops)/2 of a connected patch. */
void LmPatchGenus(const LmPatch *p, LmInt *chi, LmInt *genus);

/* Assemble the cotangent stiffness matrix of a patch on the unknowns dof[v] >= 0 (dof[v] < 0: fixed),
   optionally as 2x2 blocks for (u,v) with the LSCM coupling C (eq. 5).  rhs (may be NULL): nrhs new
   vectors -K_{free,fixed} * fixedval (fixedval[nrhs*v + c]; LSCM: nrhs 1, 2 values per vertex).
   `positive`: every triangle's off-diagonal entry -cot(angle)/2 is at most -LM_POSITIVE_COT_MIN/2 (all
   edge weights positive).  The matrix is built from compressed rows of the triplets. */
PetscErrorCode LmCotmatrixAssemble(const LmPatch *p, const LmInt *dof, LmInt ndof, PetscBool lscm, PetscBool positive, PetscBool uniform, LmInt nrhs, const double *fixedval, Mat *A, Vec *rhs);
/* The same matrix as coordinate triplets (duplicates to be summed, in the order LmCotmatrixAssemble adds
   them) and nrhs right-hand sides rhs[c*n + row] from fixedval[nrhs*v + c] (LSCM: nrhs 1, fixedval 2 per
   vertex).  No PETSc object: callable from worker threads. */
typedef struct {
  LmInt   n, nz;
  LmInt  *i, *j;
  double *v;
} LmTriplets;
PetscErrorCode LmCotmatrixTriplets(const LmPatch *p, const LmInt *dof, LmInt ndof, PetscBool lscm, PetscBool positive, PetscBool uniform, LmInt nrhs, const double *fixedval, LmTriplets *T, double *rhs);
PetscErrorCode LmTripletsFree(LmTriplets *T);
/* The matrix of LmCotmatrixAssemble in compressed rows (duplicates summed in triplet order, columns
   sorted) and its right-hand sides as in LmCotmatrixTriplets: no PETSc object, callable from worker
   threads; LmCotmatrixMat then makes the PETSc matrix (main thread), LmCotmatrixVec a vector. */
typedef struct {
  PetscInt     n;
  PetscInt    *rs, *cj;
  PetscScalar *cv;
} LmCSR;
PetscErrorCode LmCotmatrixCSR(const LmPatch *p, const LmInt *dof, LmInt ndof, PetscBool lscm, PetscBool positive, PetscBool uniform, LmInt nrhs, const double *fixedval, LmCSR *M, double *rhs);
PetscErrorCode LmCotmatrixMat(const LmCSR *M, Mat *A);
PetscErrorCode LmCotmatrixVec(LmInt n, const double *a, Vec *v);
PetscErrorCode LmCSRFree(LmCSR *M);
/* cholesky.c: solve T x = b (T symmetric positive definite, upper triangle used) for nrhs right-hand
   sides (column-major, n each) by CHOLMOD's simplicial Cholesky with AMD ordering, directly (thread-safe:
   a private cholmod_common, no PETSc object). */
PetscErrorCode LmSparseCholeskySolve(const LmTriplets *T, LmInt nrhs, const double *b, double *x);

/* ---- harmonic.c / lscm.c -------------------------------------------------------------------- */
/* How the map systems are solved: PETSc KSP (default; prefix remesh_, -remesh_ksp_type /
   -remesh_pc_type; main thread only) or CHOLMOD directly (thread-safe). */
typedef enum { LM_MAP_SOLVER_CHOLMOD = 0, LM_MAP_SOLVER_KSP = 1 } LmMapSolver;
/* Solve A x[c] = b[c], c < nrhs, with one KSP of the stage (prefix remesh_; default Cholesky, factored
   once for all right-hand sides). */
PetscErrorCode LmRemeshSolve(Mat A, LmInt nrhs, Vec *b, Vec *x, PetscBool spd);
/* Edge weights of the harmonic map: the cotangent weights (eq. 6), Tutte's uniform weights, or the
   cotangent weights made positive (each triangle's cotangent floored at LM_POSITIVE_COT_MIN): a
   convex-combination map, one-to-one for a convex boundary (Floater 1997), equal to the harmonic map
   where the patch has no obtuse or right angles -- the fall-back when the cotangent map folds. */
typedef enum { LM_WEIGHTS_COTAN = 0, LM_WEIGHTS_UNIFORM = 1, LM_WEIGHTS_POSITIVE = 2 } LmMapWeights;
#define LM_POSITIVE_COT_MIN 0.1
/* Harmonic map of a patch (eq. 2, 6): longest loop on the unit circle by arc length, other loops free
   (Neumann), with the weights w.  uv: 2*nv output. */
PetscErrorCode LmHarmonicMap(const LmPatch *p, LmMapWeights w, LmMapSolver solver, double *uv);
/* Least-squares conformal map (eq. 3, 5): the two farthest boundary vertices pinned, free boundary. */
PetscErrorCode LmLSCMMap(const LmPatch *p, LmMapSolver solver, double *uv);
/* LmLSCMMap with the KSP solver in two steps: LmLSCMPrepare builds the system (plain C, callable from a
   worker thread), LmLSCMSolve solves it with KSP on the main thread, writes uv and frees S. */
typedef struct {
  LmInt   ndof, *dof;
  double *fix, *rhs;
  LmCSR   M;
} LmLSCMSystem;
PetscErrorCode LmLSCMPrepare(const LmPatch *p, LmLSCMSystem *S);
PetscErrorCode LmLSCMSolve(const LmPatch *p, LmLSCMSystem *S, double *uv);
/* Number of folded (non-positive, LmOrient2d) triangles of the patch in uv, after making the total
   area positive (flipping v if needed).  Also the max/min ratio of (3D area / uv area), `distortion`. */
PetscErrorCode LmMapCheck(const LmPatch *p, double *uv, LmInt *nfolded, double *distortion);

/* ---- partition.c ---------------------------------------------------------------------------- */
/* Triangle lists of the parts (kept in step with part[] by the functions below). */
typedef struct {
  LmInt   n, cap;
  LmInt  *cnt;
  LmInt **tri;
} LmPartLists;
PetscErrorCode LmPartListsFree(LmPartLists *L);
/* Partition s (with adjacency) into patches that are discs (genus 0, one boundary loop) of aspect
   ratio <= maxaspect and not bag-like (patches of area below minarea are not split for those), with at
   most maxtri triangles; tags are patch boundaries.  part: ntri output, *npart, L: the lists.  The parts
   of one level of the recursion are checked and split on nthreads threads (LmTasksRun); the result
   does not depend on nthreads. */
PetscErrorCode LmPartitionSurface(LmSurface s, double maxaspect, double minarea, LmInt maxtri, LmInt laplace_its, LmInt nthreads, LmInt *part, LmInt *npart, LmPartLists *L);
/* Split part `which` into two or more new parts (median cut of the Laplacian map between its two
   geodesically farthest vertices: the geodesic field dA/(dA+dB) improved by laplace_its CG steps;
   cut smoothed, no pinched vertex); new part ids from *npart upwards; L updated. */
PetscErrorCode LmPartitionSplit(LmSurface s, LmInt *part, LmInt which, LmInt *npart, LmPartLists *L, LmInt laplace_its);
/* After LmPartitionSplit(which) made parts [from, *npart): split them (and `which`) again until each is a
   disc within the aspect bound, as LmPartitionSurface does. */
PetscErrorCode LmPartitionRefine(LmSurface s, double maxaspect, double minarea, LmInt maxtri, LmInt laplace_its, LmInt nthreads, LmInt *part, LmInt *npart, LmPartLists *L, LmInt which, LmInt from);
/* Geometric aspect ratio pi D^2 / (4 A) of a set of triangles (D: geodesic diameter estimate). */
PetscErrorCode LmPartitionAspect(LmSurface s, LmInt ntri, const LmInt *gtri, double *aspect);

/* ---- planar meshers (planar_delaunay.c kernel, planar_frontal.c) ------------------------------ */
typedef struct {
  LmInt   np, pcap;
  double *uv;      /* 2*np */
  double *xyz;     /* 3*np mapped positions */
  LmInt  *host;    /* np: host triangle (surface index) */
  double *bary;    /* 3*np barycentric in host */
  LmInt  *gid;     /* np: global output vertex id (-1 new interior, super vertices -2) */
  LmInt   nt, tcap;
  LmInt  *t;       /* 3*nt vertices, ccw */
  LmInt  *nb;      /* 3*nt: triangle across the edge opposite vertex i */
  unsigned char *cons; /* 3*nt: edge opposite vertex i is a constraint */
  unsigned char *dead; /* nt */
  unsigned char *inside; /* nt (after classification) */
  LmInt   hint;
  /* scratch */
  LmInt  *stack, *cav, scap;
  LmInt  *newt, nnew, newcap; /* triangles made by the last insertion */
} LmDel2;

PetscErrorCode LmDel2Create(const double bbox[4], LmDel2 *d);
PetscErrorCode LmDel2Free(LmDel2 *d);
/* Insert point uv; returns its index in *id, or -1 if rejected (duplicate, on a constraint, outside
   when `inside_only`).  F (2x2 row-major, may be NULL): the cavity is Delaunay for the metric F^T F
   (anisotropic Bowyer-Watson with the metric at the new point).  X (may be NULL): the point's 3D
   position; then the insertion is refused when X is closer than dmin to a vertex it would join. */
PetscErrorCode LmDel2Insert(LmDel2 *d, const double uv[2], PetscBool inside_only, const double *F, const double *X, double dmin, LmInt *id);
/* Recover segment (a,b) as an edge by flips and mark it constrained.  *ok false on failure. */
PetscErrorCode LmDel2Recover(LmDel2 *d, LmInt a, LmInt b, PetscBool *ok);
/* Mark triangles inside the constraints (odd crossing parity from the super triangle). */
PetscErrorCode LmDel2Classify(LmDel2 *d);
double LmDel2Radius3(const LmDel2 *d, LmInt t);
/* circumcentre of triangle t measured in 3D, expressed in the parameter plane */
void LmDel2CircumcentreUV(const LmDel2 *d, LmInt t, double uv[2]);

/* The map from uv back to the surface (mapback.c): a bucket grid over the patch's uv triangles. */
typedef struct {
  const LmPatch *patch;
  const double  *uv;
  LmInt          nx, ny;
  double         x0, y0, dx, dy;
  LmInt         *cstart, *ctri;
} LmMapBack;
PetscErrorCode LmMapBackCreate(const LmPatch *p, const double *uv, LmMapBack *m);
PetscErrorCode LmMapBackFree(LmMapBack *m);
/* 3D point, host surface triangle and its barycentric coordinates of parameter point q. */
void LmMapBackEval(const LmMapBack *m, const double q[2], double x[3], LmInt *host, double bary[3]);
/* F with F^T F = J^T J, J the Jacobian of the inverse map (uv -> 3D) at q: the induced metric. */
void LmMapBackMetric(const LmMapBack *m, const double q[2], double F[4]);

/* Refine the constrained triangulation inside until triangles have the size field's size in 3D.
   frontal: Rebay's frontal-Delaunay point placement; else circumcentres (Delaunay refinement). */
PetscErrorCode LmPlanarRefine(LmDel2 *d, const LmMapBack *m, LmSizeField sf, double hscale, PetscBool frontal, LmInt maxpoints);
PetscErrorCode LmPlanarFrontalPoint(const LmDel2 *d, LmInt t, LmInt edge, double h, double uv[2]);

/* ---- optimise.c / smooth.c ------------------------------------------------------------------ */
/* Vertex -> incident triangles in compressed rows: the triangles of vertex v are vt[vs[v] .. vs[v+1]), in
   increasing order.  tri holds 3 * ntri vertex indices in [0, np); vs has np + 1 entries, vt 3 * ntri, fill (scratch)
   np.  Not collective. */
void LmVertexTriangles(LmInt np, LmInt ntri, const LmInt *tri, LmInt *vs, LmInt *vt, LmInt *fill);
typedef struct {
  LmSurface      in;     /* surface points live on (with adjacency) */
  LmInt         *vtstart, *vt; /* vertex -> incident triangles of `in` */
  float         *sph;    /* 4 per triangle: bounding sphere centre and radius, rounded outwards (culls the walk's tests) */
} LmProjector;
PetscErrorCode LmProjectorCreate(LmSurface in, LmProjector *pr);
PetscErrorCode LmProjectorFree(LmProjector *pr);
/* Closest point of `in` to q found by a local walk from triangle *host (updated). */
void LmProjectorProject(const LmProjector *pr, const double q[3], LmInt *host, double out[3]);

/* ---- guard.c: no self-intersection from a local change ------------------------------------- */
typedef struct {
  LmSurface      sh;           /* snapshot of the live triangles (kept up to date, see guard.c) */
  LmAABBTree     tree;         /* over sh; boxes only grow between snapshots */
  LmInt         *sid;          /* snapshot triangle -> surface triangle */
  LmInt         *inv, ninv;    /* surface triangle -> snapshot triangle or -1 */
  LmInt         *pos, *leaf, *parent; /* tree position of a snapshot triangle, leaf of a position, parents */
  unsigned char *dirty;        /* per surface triangle: new since the snapshot (in dl) */
  LmInt          dcap, *dl, ndl, dlcap;
  LmInt         *cand, ncand, ccap; /* scratch */
  uint64_t       planar;       /* bit t: tag t (< 64) is planar (a cap) */
  PetscBool      off;          /* no guard */
  LmInt          nrebuild, nreject;
  PetscInt64     nquery, ntest;
} LmGuard;
/* (Re)take the snapshot of s (dead triangles, tri[0] < 0, skipped) and build its tree.  Needed again
   whenever triangle ids change.  g may be NULL (no guard) in all these functions. */
PetscErrorCode LmGuardRebuild(LmGuard *g, LmSurface s);
PetscErrorCode LmGuardFree(LmGuard *g);
/* Point v of s was moved or added (call before LmGuardTouch on its triangles). */
PetscErrorCode LmGuardPoint(LmGuard *g, LmSurface s, LmInt v);
/* Triangle t of s changed (vertices renamed or moved) or is new. */
PetscErrorCode LmGuardTouch(LmGuard *g, LmSurface s, LmInt t);
/* Would the n triangles tv[3k..3k+2] with corners P[3k..3k+2], replacing the triangles excl[0..nex) of
   s, meet each other or any other triangle of s other than through shared vertices or edges (exact
   predicates)?  *clear = PETSC_TRUE when not (always with g NULL or before the first snapshot). */
PetscErrorCode LmGuardClear(LmGuard *g, LmSurface s, LmInt n, const LmInt *tv, const double *const *P, LmInt nex, const LmInt *excl, PetscBool *clear);

/* Edge swaps and tangential smoothing of `out` (vertices projected onto pr->in); fixed[v] vertices
   stay, constrained edges (tag or open boundaries) are never swapped.  With a size field sf, first
   `niter` rounds of isotropic edge splits/collapses/valence flips/tangential smoothing to the size
   hscale * sf (Botsch & Kobbelt 2004).  *host, *fixed: PetscMalloc'd arrays of out->np entries, replaced
   by larger ones when vertices are added. */
PetscErrorCode LmOptimise(LmSurface out, const LmProjector *pr, LmSizeField sf, double hscale, LmInt **host, unsigned char **fixed, LmInt niter, LmInt *nswaps);

/* Taubin lambda/mu smoothing (volume-preserving to first order); boundary and tag-boundary vertices
   stay; no vertex moves farther than maxdisp (> 0; 0: unbounded).  Output: the largest distance a
   vertex moved. */
PetscErrorCode LmTaubinSmooth(LmSurface s, LmInt iterations, double lambda, double mu, double maxdisp, double *maxmove);

static inline double LmTriKappa(const double *a, const double *b, const double *c)
{
  double u[3], v[3], w[3];
  LmSub3(b, c, u);
  LmSub3(c, a, v);
  LmSub3(a, b, w);
  double la = LmNorm3(u), lb = LmNorm3(v), lc = LmNorm3(w);
  double num = (-la + lb + lc) * (la - lb + lc) * (la + lb - lc), den = la * lb * lc;
  if (!(den > 0) || num <= 0) return 0;
  return num / den;
}

#endif
