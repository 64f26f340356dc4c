/* Spatial search over a surface's triangles and exact triangle intersection tests.
 *
 *  - LmAABBTree: a bounding-volume hierarchy of axis-aligned boxes over the triangles of an
 *    LmSurface, stored in flat arrays (node boxes as floats rounded outwards, child and range
 *    indices).  Built in O(n log n) (Morton-code order, then top-down splits at the highest
 *    differing code bit).  Queries: closest point (optionally among triangles of one tag and within
 *    a maximum distance), first hit of a ray or segment, all triangles overlapping a box, and an
 *    exact inside/outside test for closed surfaces.
 *  - LmTriTriIntersect*: exact triangle-triangle intersection tests built on LmOrient3d/LmOrient2d.
 *  - LmSurfaceFindSelfIntersections: pairs of intersecting, non-adjacent triangles of a surface.
 *
 * The tree reads the surface's xyz/tri/tag arrays at query time (it does not copy them): refit it
 * (LmAABBTreeRefit) after moving points or changing tags, rebuild it after changing triangles.  None of these functions is collective; queries on one
 * tree from several threads are safe (they do not modify it). */
#ifndef LUMEN_AABB_H
#define LUMEN_AABB_H

#include "lmmesh.h"

typedef struct _p_LmAABBTree *LmAABBTree;
struct _p_LmAABBTree {
  LmSurface s;         /* the surface (borrowed, not owned) */
  LmInt     ntri;      /* triangles in the tree (= s->ntri at build time) */
  LmInt     nnodes;    /* nodes; node 0 is the root */
  float    *box;       /* 6*nnodes: xmin,ymin,zmin,xmax,ymax,zmax (rounded outwards) */
  LmInt    *child;     /* nnodes: first child (the second is child+1), or -1 for a leaf */
  LmInt    *first;     /* nnodes: first index into perm of the node's triangles */
  LmInt    *count;     /* nnodes: number of triangles under the node */
  uint64_t *tagmask;   /* nnodes: bit (tag & 63) set when a triangle of that tag is under the node */
  LmInt    *perm;      /* ntri: triangle ids in tree order */
  float    *tribox;    /* 6*ntri: box of triangle perm[k] (rounded outwards) */
};

/* Result of a query. */
typedef struct {
  LmInt  tri;     /* triangle id, -1 when nothing was found */
  double x[3];    /* closest point / hit point */
  double dist;    /* distance to the query point (closest point) or ray parameter t (hit) */
  double bary[3]; /* barycentric coordinates of x w.r.t. the triangle's vertices 0, 1, 2 */
} LmAABBHit;

#define LM_AABB_ANY_TAG (-1)

/* LmAABBTreeCreate - builds the tree over all triangles of s (O(n log n)).  Input: s (kept by
   reference; must outlive the tree and not change).  Output: tree.  Not collective. */
PETSC_EXTERN PetscErrorCode LmAABBTreeCreate(LmSurface s, LmAABBTree *tree);
/* LmAABBTreeRefit - refits the boxes after points of the surface moved or tags changed (same
   triangles; the hierarchy is kept, so queries stay exact but slow down if points moved far).
   Not collective. */
PETSC_EXTERN PetscErrorCode LmAABBTreeRefit(LmAABBTree tree);
/* LmAABBTreeDestroy - frees the tree and sets it to NULL.  Not collective. */
PETSC_EXTERN PetscErrorCode LmAABBTreeDestroy(LmAABBTree *tree);

/* LmAABBTreeClosestPoint - the point of the surface closest to x.  Inputs: x; tag: only triangles
   with this tag (LM_AABB_ANY_TAG for all); maxdist: ignore triangles farther than this (<= 0 or
   PETSC_MAX_REAL: no limit).  Output: hit (tri = -1 when no triangle qualifies; ties go to the
   lower triangle id).  Not collective. */
PETSC_EXTERN PetscErrorCode LmAABBTreeClosestPoint(LmAABBTree tree, const double x[3], LmInt tag, double maxdist, LmAABBHit *hit);

/* LmAABBTreeRayHit - first triangle hit by the ray o + t d with tmin <= t <= tmax (a segment from
   p to q is o = p, d = q - p, tmin = 0, tmax = 1; tmin > 0 skips hits at the origin).  Both faces
   count.  Output: hit (tri = -1 when none, else dist = t, x and bary of the hit).  The hit test is
   floating-point (Moller-Trumbore with a relative tolerance of 1e-12 on edges, so rays through an
   edge or vertex are not lost between two triangles).  Not collective. */
PETSC_EXTERN PetscErrorCode LmAABBTreeRayHit(LmAABBTree tree, const double o[3], const double d[3], double tmin, double tmax, LmAABBHit *hit);

/* LmAABBTreeBoxQuery - calls f(ctx, tri) for each triangle whose bounding box overlaps box (closed)
   [xmin,ymin,zmin,xmax,ymax,zmax]; with exact = PETSC_TRUE only for triangles that themselves meet the
   box (separating-axis test, floating point).  A non-zero return of f stops the query and is
   returned.  Not collective. */
PETSC_EXTERN PetscErrorCode LmAABBTreeBoxQuery(LmAABBTree tree, const double box[6], PetscBool exact, PetscErrorCode (*f)(void *ctx, LmInt tri), void *ctx);
/* LmAABBTreeBoxList - the same as a list: *n triangle ids in *list (ascending; caller frees with
   PetscFree).  Not collective. */
PETSC_EXTERN PetscErrorCode LmAABBTreeBoxList(LmAABBTree tree, const double box[6], PetscBool exact, LmInt *n, LmInt **list);

/* LmAABBTreePointInside - is x inside the closed surface?  Parity of the crossings of a segment from x
   to far outside, each decided exactly with LmOrient3d; a segment through an edge or vertex is
   replaced by one in another (deterministic pseudo-random) direction.  Points on the surface count as
   inside.  Meaningful for closed surfaces (for open or self-intersecting ones the answer is the
   parity along one ray).  Not collective. */
PETSC_EXTERN PetscErrorCode LmAABBTreePointInside(LmAABBTree tree, const double x[3], PetscBool *inside);

/* LmClosestPointTriangle - closest point of triangle (a,b,c) to x: point q, barycentrics bary
   (q = bary0 a + bary1 b + bary2 c); returns the squared distance.  Handles degenerate triangles. */
PETSC_EXTERN double LmClosestPointTriangle(const double x[3], const double a[3], const double b[3], const double c[3], double q[3], double bary[3]);

/* ---------------------------------------------------------------------------------------------- */
/* Exact intersection tests (closed sets; signs from LmOrient3d/LmOrient2d; degenerate triangles   */
/* are handled as the union of their edges).                                                      */
/* ---------------------------------------------------------------------------------------------- */
/* LmSegmentTriangleIntersect - does the closed segment pq meet the closed triangle (a,b,c)? */
PETSC_EXTERN PetscBool LmSegmentTriangleIntersect(const double p[3], const double q[3], const double a[3], const double b[3], const double c[3]);
/* LmTriTriIntersect - do the closed triangles (a0,a1,a2) and (b0,b1,b2) meet? */
PETSC_EXTERN PetscBool LmTriTriIntersect(const double *const a[3], const double *const b[3]);
/* LmTriTriIntersectAdjacent - like LmTriTriIntersect for two triangles of one mesh with vertex ids
   ia[3], ib[3], ignoring contact through the vertices or edge they share: true only when they meet
   elsewhere (e.g. folded over each other, or crossing away from the shared vertex).  Two triangles
   with the same three vertices intersect. */
PETSC_EXTERN PetscBool LmTriTriIntersectAdjacent(const double *const a[3], const LmInt ia[3], const double *const b[3], const LmInt ib[3]);

/* LmSurfaceFindSelfIntersections - pairs of triangles of s that intersect, other than through
   shared vertices/edges (LmTriTriIntersectAdjacent), found with a dual traversal of an AABB tree.
   Inputs: s; maxpairs: room in pairs/locations.  Outputs: *npairs = number of intersecting pairs
   found (all of them, even beyond maxpairs); pairs[2k], pairs[2k+1] (first < second) and
   locations[3k..3k+2] (centroid of the crossing points of the pair, or of the two triangle
   centroids for coplanar overlaps) for k < min(*npairs, maxpairs), sorted by pair.  pairs and
   locations may be NULL when maxpairs is 0.  Not collective. */
PETSC_EXTERN PetscErrorCode LmSurfaceFindSelfIntersections(LmSurface s, LmInt maxpairs, LmInt *npairs, LmInt *pairs, double *locations);
/* LmSurfaceFindSelfIntersectionsSkip - the same, but pairs of triangles that both carry the same tag from
   skip[0..nskip) are not tested: for regions the caller built as planar, non-overlapping triangulations
   (lumen's caps), whose nearly coplanar pairs would otherwise all take the exact-arithmetic path.  Pairs
   across different tags (a cap against the wall) are still tested.  Not collective. */
PETSC_EXTERN PetscErrorCode LmSurfaceFindSelfIntersectionsSkip(LmSurface s, LmInt nskip, const LmInt *skip, LmInt maxpairs, LmInt *npairs, LmInt *pairs, double *locations);
/* LmSurfaceFindSelfIntersectionsThreads - the same on up to nthreads threads (independent sub-traversals
   of the tree, lmtasks.h); the result does not depend on nthreads. */
PETSC_EXTERN PetscErrorCode LmSurfaceFindSelfIntersectionsThreads(LmSurface s, LmInt nskip, const LmInt *skip, LmInt nthreads, LmInt maxpairs, LmInt *npairs, LmInt *pairs, double *locations);

#endif
