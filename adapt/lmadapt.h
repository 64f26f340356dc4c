/* lumen adapt: metric-driven anisotropic adaptation of tetrahedral meshes.
 *
 * Metrics are symmetric positive definite 3x3 tensors stored per vertex as 6 doubles in the medit
 * .sol order (m11, m12, m22, m13, m23, m33).  A metric M prescribes the size h along a unit direction u
 * by u^T M u = 1/h^2; a mesh is "unit" for M when every edge has metric length ~1.
 *
 * The adapter (LmAdapt) changes a tetrahedral mesh by local operations in metric space - edge split,
 * edge collapse, edge swap (3-2 and n-to-2n-4 edge removal), face swap (2-3) and vertex smoothing -
 * each accepted only if every new tetrahedron has LmOrient3d > 0 and its metric radius ratio is not
 * below a floor.  Boundary triangles (LmVolume btri/btri_tag) are carried as tags on tetrahedron faces
 * and rebuilt after adaptation; face tags, region tags, ridges (edges between tags or with a sharp
 * dihedral angle) and corners are preserved.  New and moved boundary points are projected onto the
 * surface: by a user projection (LmAdaptSetProjection), or, for a tag whose input faces are coplanar,
 * onto that plane (caps stay planar).  Prisms (boundary layers) are kept as they are: vertices and faces
 * they touch are frozen, the tetrahedral core is adapted (see adapt/README.md).
 *
 * Nothing here is collective: every function acts on one rank's data.
 */
#ifndef LUMEN_ADAPT_H
#define LUMEN_ADAPT_H

#include "lmmesh.h"

/* ------------------------------------------------------------------------------------------ */
/* Metric tensors (metric.c)                                                                   */
/* ------------------------------------------------------------------------------------------ */
typedef enum { LM_METRIC_INTERP_LOG = 0, LM_METRIC_INTERP_LINEAR = 1 } LmMetricInterp;

/* LmMetricEigen - eigen-decomposition of a symmetric tensor m (Jacobi rotations).  Output: lambda[3]
   eigenvalues, vec[9] eigenvectors as columns (vec[3*i+k] = component i of vector k). */
PETSC_EXTERN void LmMetricEigen(const double m[6], double lambda[3], double vec[9]);
/* LmMetricFromEigen - m = V diag(lambda) V^T. */
PETSC_EXTERN void LmMetricFromEigen(const double lambda[3], const double vec[9], double m[6]);
/* LmMetricIsotropic - m = I / h^2. */
PETSC_EXTERN void LmMetricIsotropic(double h, double m[6]);
/* LmMetricFromSizes - metric with sizes h[k] along the orthonormal directions dir[3*k..3*k+2]. */
PETSC_EXTERN void LmMetricFromSizes(const double h[3], const double dir[9], double m[6]);
/* LmMetricDet - determinant of m. */
PETSC_EXTERN double LmMetricDet(const double m[6]);
/* LmMetricLength2 - e^T m e. */
PETSC_EXTERN double LmMetricLength2(const double m[6], const double e[3]);
/* LmMetricIntersect - the intersection of m1 and m2 by simultaneous reduction (Alauzet & Frey,
   "Anisotropic mesh adaptation for CFD computations", CMAME 2010, sec. 2): in the basis P that
   diagonalises m1^{-1} m2, m = P^{-T} diag(max(p1_i, p2_i)) P^{-1}, the largest ellipsoid-wise
   constraint.  Output m (may alias m1 or m2). */
PETSC_EXTERN void LmMetricIntersect(const double m1[6], const double m2[6], double m[6]);
/* LmMetricInterpolate - weighted interpolation of n metrics ms[6*i] with weights w[i] (summing to
   1): log-Euclidean m = exp(sum w_i log m_i) (Arsigny et al., SIAM J. Matrix Anal. Appl. 2007) or
   linear m = sum w_i m_i. */
PETSC_EXTERN void LmMetricInterpolate(LmMetricInterp mode, int n, const double w[], const double ms[], double m[6]);
/* LmMetricClampSizes - clamp the eigenvalues of each of the n metrics so that sizes lie in
   [hmin, hmax] and the anisotropy ratio hmax_dir/hmin_dir is at most amax (amax <= 1: no limit);
   non-positive eigenvalues are taken as |lambda| (an absolute Hessian).  In place. */
PETSC_EXTERN void LmMetricClampSizes(LmInt n, double *met, double hmin, double hmax, double amax);
/* LmMetricComplexity - C = sum over tets of vol * mean_vertices sqrt(det M), the continuous
   number of vertices (Loseille & Alauzet, SIAM J. Numer. Anal. 2011); a unit mesh has about
   C / (1/(6 sqrt 2)) = 8.5 C tets (the volume of the unit regular tet) and 1.5 C vertices. */
PETSC_EXTERN PetscErrorCode LmMetricComplexity(LmVolume v, const double *met, double *complexity);
/* LmMetricNormalizeLp - turn absolute Hessians h (6 per vertex, in place) into the L^p-optimal metric
   of complexity N for the interpolation error of a P1 field (Loseille & Alauzet 2011, eq. (19)):
   M = N^{2/3} (int det|H|^{p/(2p+3)})^{-2/3} det|H|^{-1/(2p+3)} |H|, then clamps with hmin/hmax/amax.
   p >= 1 (p = 2 is usual). */
PETSC_EXTERN PetscErrorCode LmMetricNormalizeLp(LmVolume v, double *h, double p, double N, double hmin, double hmax, double amax);
/* LmMetricGradation - bound the growth of the sizes along every edge by the factor beta (> 1)
   per unit of length (Alauzet, "Size gradation control of anisotropic meshes", FEAD 2010: the metric
   at y is intersected with the one at x grown by (1 + |xy|_Mx ln beta)^-2), sweeping the edges until
   nothing changes (at most 20 sweeps).  In place. */
PETSC_EXTERN PetscErrorCode LmMetricGradation(LmVolume v, double *met, double beta);
/* LmMetricEdgeLength - metric length of edge (x,y) with metrics mx, my at its ends, assuming the
   size varies geometrically along it: (lx - ly)/ln(lx/ly) with lx = |xy|_mx. */
PETSC_EXTERN double LmMetricEdgeLength(const double x[3], const double y[3], const double mx[6], const double my[6]);

/* ------------------------------------------------------------------------------------------ */
/* Quality (quality.c)                                                                          */
/* ------------------------------------------------------------------------------------------ */
/* LmMetricRadiusRatio - radius ratio 3 r_in / r_circ of tet (a,b,c,d) measured in the metric
   m (the mean of its vertices' metrics is usual); 1 for the regular tet, 0 when flat, negative when
   inverted.  From edge lengths, face areas and volume in the metric (Crelle's formula for r_circ). */
PETSC_EXTERN double LmMetricRadiusRatio(const double *a, const double *b, const double *c, const double *d, const double m[6]);

#define LM_ADAPT_HIST_BINS 10
/* Histogram bin edges of metric edge lengths: 0, .3, .5, .6, 1/sqrt2, 1, sqrt2, 1.7, 2, 3, inf. */
PETSC_EXTERN const double LmAdaptHistEdges[LM_ADAPT_HIST_BINS + 1];

typedef struct {
  LmInt  np, ntet, nedges;
  LmInt  hist[LM_ADAPT_HIST_BINS]; /* metric edge lengths per bin of LmAdaptHistEdges */
  double frac_unit;                /* fraction of edges with length in [1/sqrt2, sqrt2] */
  double lmin, lmax, lmean;        /* metric edge lengths */
  double qmin, qmean;              /* metric radius ratios (mean metric of the 4 vertices) */
  LmInt  nbad;                     /* tets with metric radius ratio < 0.1 */
  LmInt  ninverted;                /* tets with LmOrient3d <= 0 */
  double vmin;                     /* smallest Euclidean volume */
} LmMeshMetricStats;

/* LmMeshMetricStats - edge-length histogram and quality of the tets of v in the metric met (6*np).
   Not collective. */
PETSC_EXTERN PetscErrorCode LmMeshComputeMetricStats(LmVolume v, const double *met, LmMeshMetricStats *st);
PETSC_EXTERN PetscErrorCode LmMeshMetricStatsPrint(const LmMeshMetricStats *st, const char *label);

/* ------------------------------------------------------------------------------------------ */
/* The adapter (adapt.c)                                                                        */
/* ------------------------------------------------------------------------------------------ */
typedef struct _p_LmAdapt *LmAdapt;

/* Projection of a point x near the boundary patch with face tag `tag` onto the true surface: y.
   Return 0; may be called with x == y. */
typedef PetscErrorCode (*LmAdaptProjectFn)(void *ctx, LmInt tag, const double x[3], double y[3]);
/* Unit normal n (either orientation) of the true surface of face tag `tag` at the point closest to x.
   Return 0. */
typedef PetscErrorCode (*LmAdaptNormalFn)(void *ctx, LmInt tag, const double x[3], double n[3]);
/* An analytic metric m at x (used for new and moved points instead of interpolation when set). */
typedef PetscErrorCode (*LmAdaptMetricFn)(void *ctx, const double x[3], double m[6]);

typedef struct {
  LmInt  nsplit, ncollapse, nswap32, nswapedge, nswap23, nsmooth; /* accepted operations */
  LmInt  nrejected;                                               /* rejected attempts (validity, quality) */
  LmInt  nrej_split, nrej_collapse;                               /* of which splits, collapses */
  LmInt  iterations;
  LmInt  np_in, ntet_in, np_out, ntet_out;
  double seconds;            /* wall time of LmAdaptApply */
  double cpu_seconds;        /* processor time of LmAdaptApply (one core) */
  LmMeshMetricStats before, after;
} LmAdaptReport;

/* LmAdaptCreate - a new adapter with defaults.  Not collective. */
PETSC_EXTERN PetscErrorCode LmAdaptCreate(LmAdapt *ad);
/* LmAdaptSetFromOptions - reads -adapt_maxit (30), -adapt_qfloor (0.1, radius ratio floor of
   accepted operations), -adapt_lmax (sqrt 2, split above), -adapt_lmin (1/sqrt 2, collapse below),
   -adapt_interp log|linear, -adapt_ridge_angle (45 degrees), -adapt_nosmooth, -adapt_noswap,
   -adapt_verbose. */
PETSC_EXTERN PetscErrorCode LmAdaptSetFromOptions(LmAdapt ad);
/* LmAdaptSetProjection - boundary projection onto the surface of each face tag (NULL: planar tags
   onto their plane, others kept on the discrete surface). */
PETSC_EXTERN PetscErrorCode LmAdaptSetProjection(LmAdapt ad, LmAdaptProjectFn fn, void *ctx);
/* LmAdaptSetSurfaceNormal - normal of the true surface.  With it, an operation may turn a boundary
   triangle by more than -adapt_bdy_angle when the new triangle lies within that angle of the surface's
   tangent plane at the point closest to its centroid (so wall triangles can follow an anisotropic
   metric on a curved wall); without it, or on planar tags, the turn itself is bounded.  Not collective. */
PETSC_EXTERN PetscErrorCode LmAdaptSetSurfaceNormal(LmAdapt ad, LmAdaptNormalFn fn, void *ctx);
/* LmAdaptSetSurface - the usual hooks from a reference surface s (e.g. the input's boundary or the remeshed
   wall): boundary points are projected onto the closest point of s's triangles of the same tag (any tag when
   s has none of that tag; AABB tree), and the surface normal is that closest triangle's
   (LmAdaptSetProjection + LmAdaptSetSurfaceNormal).  s is borrowed: keep it unchanged until ad is destroyed
   or another surface is set.  s NULL or empty: no hooks.  Not collective. */
PETSC_EXTERN PetscErrorCode LmAdaptSetSurface(LmAdapt ad, LmSurface s);
/* LmAdaptSetMetricFunction - analytic metric for new/moved points (NULL: interpolate). */
PETSC_EXTERN PetscErrorCode LmAdaptSetMetricFunction(LmAdapt ad, LmAdaptMetricFn fn, void *ctx);
/* LmAdaptSetVerbose - print per-iteration progress. */
PETSC_EXTERN PetscErrorCode LmAdaptSetVerbose(LmAdapt ad, PetscBool verbose);
/* LmAdaptApply - adapt the tets of in to the vertex metric met (6*in->np).  Output: a new volume
   *out (caller destroys) with boundary triangles and tags rebuilt, and *metout (6*(*out)->np,
   PetscFree by the caller; may be NULL if not wanted).  in is not changed.  Not collective. */
PETSC_EXTERN PetscErrorCode LmAdaptApply(LmAdapt ad, LmVolume in, const double *met, LmVolume *out, double **metout);
/* LmAdaptGetReport - the report of the last LmAdaptApply. */
PETSC_EXTERN PetscErrorCode LmAdaptGetReport(LmAdapt ad, LmAdaptReport *rep);
PETSC_EXTERN PetscErrorCode LmAdaptReportPrint(const LmAdaptReport *rep);
/* LmAdaptDestroy - frees ad and sets it to NULL. */
PETSC_EXTERN PetscErrorCode LmAdaptDestroy(LmAdapt *ad);

/* ------------------------------------------------------------------------------------------ */
/* Hessian recovery (hessian.c) and boundary-layer metric (blmetric.c)                         */
/* ------------------------------------------------------------------------------------------ */
/* LmRecoverGradient - nodal gradients g (3*np) of the P1 field f (np) by the volume-weighted mean
   of the constant tet gradients over each vertex's ball (Clement / lumped L2 projection). */
PETSC_EXTERN PetscErrorCode LmRecoverGradient(LmVolume v, const double *f, double *g);
/* LmRecoverHessian - nodal Hessians hess (6*np, medit order) of the P1 field f by applying the
   recovered gradient twice and symmetrising; exact for quadratics at vertices whose ball is
   point-symmetric (structured interior), second-order accurate on smooth fields elsewhere in the
   interior.  Boundary vertices get the value of their nearest interior neighbour's ball average. */
PETSC_EXTERN PetscErrorCode LmRecoverHessian(LmVolume v, const double *f, double *hess);

/* LmRecoverSurfaceHessian - tangential Hessians (6*np, medit order; zero off the surface) of the P1 field f
   restricted to the boundary triangles of v whose tag is in tags[ntags], by the same double Clement
   projection in the triangles' planes, each recovered gradient projected onto the vertex tangent plane and
   the result onto it too (P H P).  Also nrm (3*np): the unit vertex normals of those triangles (area-weighted;
   zero off the surface).  Not collective. */
PETSC_EXTERN PetscErrorCode LmRecoverSurfaceHessian(LmVolume v, LmInt ntags, const LmInt tags[], const double *f, double *hess, double *nrm);

typedef struct {
  double first;     /* -adapt_bl_first: wall-normal size at the wall */
  double growth;    /* -adapt_bl_growth: d(h_n)/d(distance), linear growth (0.2) */
  double aspect;    /* -adapt_bl_aspect: tangential size / normal size (3) */
  double thickness; /* -adapt_bl_thickness: distance beyond which no layer metric is imposed */
} LmBLMetricParams;

/* LmBLMetricSetFromOptions - fills p from the -adapt_bl_* options (defaults given above; first
   0.01, thickness 10*first). */
PETSC_EXTERN PetscErrorCode LmBLMetricSetFromOptions(LmBLMetricParams *p);
/* LmBLMetricFromDistance - boundary-layer metric at n points from their wall distance dist[i] and
   unit wall normal nrm[3i..]: h_n = first + growth*dist, h_t = aspect*h_n,
   M = n n^T / h_n^2 + (I - n n^T) / h_t^2 where dist < thickness; elsewhere nothing (met untouched
   unless intersect is false, then M = I/h_t(thickness)^2).  With intersect true the result is
   intersected with met in place. */
PETSC_EXTERN PetscErrorCode LmBLMetricFromDistance(const LmBLMetricParams *p, LmInt n, const double *dist, const double *nrm, PetscBool intersect, double *met);
/* LmWallDistance - distance and unit direction (from the closest wall point towards the point) of
   each vertex of v to the boundary triangles whose tag is in tags[ntags] (exact closest point on
   triangles, accelerated by a uniform bucket grid).  Outputs dist (np), nrm (3*np). */
PETSC_EXTERN PetscErrorCode LmWallDistance(LmVolume v, LmInt ntags, const LmInt tags[], double *dist, double *nrm);

/* ------------------------------------------------------------------------------------------ */
/* Solution transfer (transfer.c)                                                              */
/* ------------------------------------------------------------------------------------------ */
/* LmTransferLocate - for each of the n points pts (3n) the tet of v containing it (walking through
   tet adjacency from the previous hit, with a bucket-grid start) and its barycentric coordinates
   bary (4n).  Points outside v get the closest tet found with clamped coordinates (so boundary
   points off by round-off still interpolate).  Outputs tet (n), bary (4n). */
PETSC_EXTERN PetscErrorCode LmTransferLocate(LmVolume v, LmInt n, const double *pts, LmInt *tet, double *bary);
/* LmVolumeEdges - the unique edges of the tets of v, (a < b) pairs sorted lexicographically;
   the P2 degree-of-freedom order of lumen: vertices then these edges.  Output *ne, *edges (2*ne, PetscFree). */
PETSC_EXTERN PetscErrorCode LmVolumeEdges(LmVolume v, LmInt *ne, LmInt **edges);
/* LmTransferP1 - interpolate the P1 field fo (bs values per vertex of vo) to the vertices of vn: fn. */
PETSC_EXTERN PetscErrorCode LmTransferP1(LmVolume vo, LmInt bs, const double *fo, LmVolume vn, double *fn);
/* LmTransferP2 - interpolate the P2 field fo (bs values per vertex, then per edge of eo[2*neo] as
   from LmVolumeEdges) of vo to the P2 nodes of vn (vertices, then edges en[2*nen]): fn. */
PETSC_EXTERN PetscErrorCode LmTransferP2(LmVolume vo, LmInt neo, const LmInt *eo, LmInt bs, const double *fo, LmVolume vn, LmInt nen, const LmInt *en, double *fn);

/* ------------------------------------------------------------------------------------------ */
/* The solve -> metric -> adapt -> transfer loop (loop.c)                                      */
/* ------------------------------------------------------------------------------------------ */
/* A flow solver seen by the loop.  solve: solve on mesh (P2 velocity u: 3 per P2 node in the
   LmVolumeEdges order, P1 pressure p: 1 per vertex), starting from the guess in u, p when
   have_guess; writes the solution into u, p (allocated by the loop).  summary: optional, prints a
   per-cycle line (e.g. a WSS summary) and writes CSVs with the cycle number in their names. */
typedef struct {
  PetscErrorCode (*solve)(void *ctx, LmVolume mesh, LmInt ne, const LmInt *edges, PetscBool have_guess, double *u, double *p);
  PetscErrorCode (*summary)(void *ctx, LmInt cycle, LmVolume mesh, LmInt ne, const LmInt *edges, const double *u, const double *p);
  /* wall: optional, a scalar per vertex of mesh on the wall (f, np values; only the wall vertices are read),
     e.g. the WSS magnitude of the last solve, for the wall metric (-adapt_wall_err) */
  PetscErrorCode (*wall)(void *ctx, LmVolume mesh, double *f);
  void *ctx;
} LmAdaptSolver;

typedef struct {
  LmInt            cycles;     /* -adapt_cycles (4) */
  double           complexity; /* -adapt_complexity (target N, default: ntet/8.5 of the input) */
  double           p;          /* -adapt_lp (2) */
  double           hmin, hmax, amax, gradation; /* -adapt_hmin, -adapt_hmax, -adapt_amax, -adapt_gradation (1.3) */
  PetscBool        use_bl;     /* -adapt_bl: intersect with the boundary-layer metric */
  LmBLMetricParams bl;
  LmInt            nwall;      /* wall tags for the layer metric (default LM_TAG_WALL) */
  LmInt            wall[8];
  PetscBool        bl_fixed;   /* -adapt_bl_fixed: the layer (and wall) metric keeps its sizes; only the flow
                                  metric is scaled to reach the complexity */
  double           wall_err;   /* -adapt_wall_err: relative interpolation error of the wall field (0: no wall metric) */
  double           wall_hmax;  /* -adapt_wall_hmax: largest tangential wall size (default hmax) */
  double           goal_weight; /* -adapt_goal_weight a: error weight 1 + a exp(-(r/L)^2) about goal_point (0: none) */
  double           goal_point[3]; /* -adapt_goal_point x,y,z */
  double           goal_width; /* -adapt_goal_width L */
} LmAdaptLoopParams;

PETSC_EXTERN PetscErrorCode LmAdaptLoopParamsSetFromOptions(LmAdaptLoopParams *lp);
/* LmAdaptLoopMetric - metric from the P2 velocity u (vertex part): the Hessian of |u| and of each
   component, each L^p-normalised and intersected (the flow metric), then the boundary-layer metric
   (-adapt_bl), the wall metric (with wallf, the wall field per vertex, and -adapt_wall_err: tangential sizes
   from the surface Hessian of wallf, h^2 |H_t| = 8 err mean|wallf|, normal size -adapt_bl_first), clamps and
   gradation, the whole scaled to the complexity; with -adapt_bl_fixed only the flow metric is scaled (so the
   layer's wall-normal and the wall's tangential sizes are kept).  With -adapt_goal_weight a the error is weighted by
   1 + a exp(-(r/L)^2) about -adapt_goal_point (r the distance, L -adapt_goal_width): Hessians times the weight,
   the fixed metric times the weight.  wallf may be NULL.  Output met (6*np). */
PETSC_EXTERN PetscErrorCode LmAdaptLoopMetric(const LmAdaptLoopParams *lp, LmVolume mesh, const double *u, const double *wallf, double *met);
/* LmAdaptSplitClosedTets - splits at its centroid (1 -> 4, orientation kept) every tetrahedron of v whose six
   edges all lie on boundary triangles: its ten P2 velocity nodes are all on the boundary, which with no-slip walls
   can leave a P1 pressure node without free velocity nodes (a singular Taylor-Hood system).  Output: the number
   split (*nsplit).  Called by LmAdaptLoop on every adapted mesh.  Not collective. */
PETSC_EXTERN PetscErrorCode LmAdaptSplitClosedTets(LmVolume v, LmInt *nsplit);
/* LmAdaptLoop - runs lp->cycles times solve -> metric -> adapt -> transfer, printing per cycle the
   elements, metric edge-length histogram and worst quality (and the solver summary).  *mesh is replaced
   by the last adapted mesh; *u (3 per vertex: the vertex part of the P2 velocity) and *p (1 per vertex)
   receive the last solution (may be NULL; PetscFree). */
PETSC_EXTERN PetscErrorCode LmAdaptLoop(LmAdapt ad, const LmAdaptLoopParams *lp, const LmAdaptSolver *solver, LmVolume *mesh, double **u, double **p);

#endif
