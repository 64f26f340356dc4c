/* lumen repair: from a raw segmented surface (triangle soup) to a closed, consistently outward-oriented,
 * tagged 2-manifold.
 *
 * Pipeline (LmRepairApply, each step one file):
 *   weld.c        weld duplicate vertices (spatial hash, tolerance relative to the bounding-box diagonal)
 *   degenerate.c  drop repeated-vertex triangles, fix/drop exactly collinear ones, drop duplicate triangles
 *   nonmanifold.c cut non-manifold edges and split every vertex into its disc/half-disc fans
 *   components.c  drop tiny disconnected pieces
 *   orient.c      consistent orientation (BFS over the adjacency), outward (positive volume per component)
 *   holes.c       fill small holes (ear clipping)
 *   caps.c        cap the open ends with planar triangulations (least-squares plane, ear clipping,
 *                 constrained Delaunay flips, interior points), tag inlet / outlet_k; cap patches given in the
 *                 input (tags other than wall) and flat end faces of closed input are recognised as caps
 *   handles.c     remove short handles (shortest non-separating loops, cut and cap)
 *   intersect.c   report self-intersections with their location
 * All functions act on one rank's data and are not collective.  Tags: walls LM_TAG_WALL, caps LM_TAG_INLET
 * and LM_TAG_OUTLET0 + k, named in s->tags by LmTagTableSetStandard(). */
#ifndef LUMEN_REPAIR_H
#define LUMEN_REPAIR_H

#include "lmmesh.h"

/* Options of the pipeline (command-line names in brackets; LmRepairSetFromOptions reads them). */
typedef struct {
  double    weld_tol;        /* [-repair_weld_tol] weld distance / bounding-box diagonal (default 1e-7), >= 0 */
  double    min_component;   /* [-repair_min_component] drop pieces with area below this fraction of the total (0.01) */
  double    max_hole;        /* [-repair_max_hole] loops with perimeter below this fraction of the largest loop's
                                perimeter are holes to fill, the others are open ends (0.1) */
  PetscBool cap;             /* [-repair_cap] cap the open ends (default true); false leaves them open */
  PetscBool cap_refine;      /* [-repair_cap_refine] interior points in caps, sized like the rim edges (true) */
  PetscBool inlet_point_set; /* [-repair_inlet_point x,y,z] the cap nearest this point is the inlet */
  double    inlet_point[3];
  double    max_handle;      /* [-repair_max_handle L] remove handles whose shortest loop is shorter than L (0: off) */
  PetscBool flat_caps;       /* [-repair_flat_caps] on closed input, tag planar end faces as caps (true) */
  double    flat_angle;      /* [-repair_flat_angle] degrees: sharp-edge angle bounding flat end faces (60) */
  PetscBool selfint;         /* [-repair_selfintersections] detect self-intersections (true) */
  LmInt     threads;         /* [-repair_threads N] threads of the self-intersection search (0: cores, at most 4, from 250k triangles) */
} LmRepairOptions;

typedef struct {
  LmInt  tag;          /* LM_TAG_INLET or LM_TAG_OUTLET0 + k */
  LmInt  ntri, nrim;   /* triangles of the cap, rim edges */
  double area;
  double center[3], normal[3]; /* area-weighted centroid, unit outward normal */
  PetscBool from_input; /* an input cap patch / flat face rather than a cap made here */
} LmRepairCap;

typedef struct {
  double length;       /* length of the cut loop */
  double center[3];    /* centroid of the loop */
  LmInt  nedges;       /* edges of the loop */
} LmRepairHandle;

typedef struct {
  LmInt  ta, tb;       /* two intersecting triangles (indices in the output surface), ta < tb */
  double x[3];         /* where: centroid of their crossing points */
} LmRepairIntersection;

typedef struct {
  LmInt  np_in, ntri_in, np_out, ntri_out;
  LmInt  nwelded;                   /* points merged into others */
  LmInt  nrepeated, ncollinear_fixed, ncollinear_dropped, nduplicate; /* degenerate / duplicate triangles */
  LmInt  nnonmanifold_edges, nsplit_vertices;
  LmInt  ncomponents_removed, ntri_components_removed;
  LmInt  nflipped, nflipped_components, nnonorientable;
  LmInt  nholes, nhole_triangles;
  LmInt  ncaps;                     /* caps (entries of caps[]) */
  LmRepairCap *caps;
  LmInt  nhandles;                  /* handles removed (entries of handles[]) */
  LmRepairHandle *handles;
  LmInt  genus_in, genus_out;       /* genus before handle removal (after closing) and of the output */
  LmInt  euler_out, ncomponents_out;
  LmInt  nselfintersections;        /* intersecting triangle pairs found (-1: not checked) */
  LmInt  nintersections_listed;     /* entries of intersections[] (at most 20) */
  LmRepairIntersection *intersections;
  double volume_out, area_out;
  double time;                      /* seconds spent in LmRepairApply */
} LmRepairReport;

typedef struct _p_LmRepair *LmRepair;
struct _p_LmRepair {
  LmRepairOptions opt;
  LmRepairReport  report;
};

/* LmRepairCreate - pipeline object with default options.  Output: r.  Not collective. */
PETSC_EXTERN PetscErrorCode LmRepairCreate(LmRepair *r);
/* LmRepairSetFromOptions - read -repair_* options (listed by -help); error on absurd values. */
PETSC_EXTERN PetscErrorCode LmRepairSetFromOptions(LmRepair r);
/* LmRepairApply - repair s in place (points and triangles renumbered, tags and tag names set).
   Fills r->report.  Error (s left unusable) when nothing remains after cleaning. */
PETSC_EXTERN PetscErrorCode LmRepairApply(LmRepair r, LmSurface s);
/* LmRepairReportView - print the report concisely to fp (stdout when NULL). */
PETSC_EXTERN PetscErrorCode LmRepairReportView(LmRepair r, FILE *fp);
/* LmRepairDestroy - free r and set it to NULL. */
PETSC_EXTERN PetscErrorCode LmRepairDestroy(LmRepair *r);

/* ---- the individual operations (each usable alone on an in-memory surface) ---------------------- */

/* LmRepairWeld - merge points closer than tol (absolute) into the first of them (spatial hash, O(n));
   points no triangle uses are dropped.  Output: nmerged points merged (may be NULL). */
PETSC_EXTERN PetscErrorCode LmRepairWeld(LmSurface s, double tol, LmInt *nmerged);
/* LmRepairRemoveDegenerate - drop triangles with a repeated vertex; an exactly collinear triangle (orient2d
   of the three coordinate projections all zero) is removed by flipping its longest edge with the neighbour
   (which keeps the surface closed), or dropped at a boundary; drop duplicate triangles (same vertex set,
   either orientation; the first is kept with the largest tag of the group).  Outputs may be NULL. */
PETSC_EXTERN PetscErrorCode LmRepairRemoveDegenerate(LmSurface s, LmInt *nrepeated, LmInt *ncollinear_fixed, LmInt *ncollinear_dropped, LmInt *nduplicate);
/* LmRepairSplitNonManifold - cut edges with more than two triangles, then give each fan (disc or half-disc)
   of every vertex its own point, so that every edge has <= 2 triangles and every vertex star is one fan.
   Outputs: nedges non-manifold edges cut, nsplit points added (may be NULL). */
PETSC_EXTERN PetscErrorCode LmRepairSplitNonManifold(LmSurface s, LmInt *nedges, LmInt *nsplit);
/* LmRepairRemoveSmallComponents - drop edge-connected pieces whose area is below frac * total area.
   Outputs: ncomp pieces and ntri triangles removed (may be NULL). */
PETSC_EXTERN PetscErrorCode LmRepairRemoveSmallComponents(LmSurface s, double frac, LmInt *ncomp, LmInt *ntri);
/* LmRepairOrient - orient every component consistently (BFS over manifold edges) and outward (positive
   enclosed volume; open components are closed virtually by a cone over each boundary loop).  Outputs:
   nflipped triangles flipped, ncomp components flipped as a whole, nbad edges left inconsistent
   (non-orientable pieces).  Needs a manifold surface (LmRepairSplitNonManifold first). */
PETSC_EXTERN PetscErrorCode LmRepairOrient(LmSurface s, LmInt *nflipped, LmInt *ncomp, LmInt *nbad);

/* Boundary loops of a manifold, consistently oriented surface (CSR: loop k is vert[start[k]..start[k+1]),
   in the direction of the boundary half-edges). */
typedef struct {
  LmInt  n;
  LmInt *start, *vert;
} LmRepairLoops;
PETSC_EXTERN PetscErrorCode LmRepairFindLoops(LmSurface s, LmRepairLoops *loops);
PETSC_EXTERN PetscErrorCode LmRepairLoopsDestroy(LmRepairLoops *loops);

/* LmRepairTriangulateLoop - close boundary loop (n vertices in boundary half-edge order) with triangles of
   the given tag: least-squares plane, projected rim, ear clipping; with refine, Delaunay flips (LmIncircle)
   and interior points spaced like the rim edges.  Output: area of the new triangles, ntri added (may be
   NULL).  The result is always a topological disc glued to the rim. */
PETSC_EXTERN PetscErrorCode LmRepairTriangulateLoop(LmSurface s, LmInt n, const LmInt *loop, LmInt tag, PetscBool refine, double *area, LmInt *ntri);
/* LmRepairFillHoles - fill the loops whose perimeter is below max_hole * (largest perimeter) or that have
   fewer than 6 edges (all when fill_all).  Outputs: nholes, ntri added (may be NULL). */
PETSC_EXTERN PetscErrorCode LmRepairFillHoles(LmSurface s, double max_hole, PetscBool fill_all, LmInt *nholes, LmInt *ntri);
/* LmRepairCapOpenEnds - cap every remaining boundary loop, recognise input cap patches (triangles tagged
   neither 0 nor wall) and, with opt->flat_caps on closed input, flat end faces; then tag all caps inlet /
   outlet_1..k (the inlet is the largest cap or the one nearest opt->inlet_point; outlets by decreasing
   area), the rest wall, and fill the tag table.  Output: caps (PetscMalloc'ed array, caller frees), ncaps. */
PETSC_EXTERN PetscErrorCode LmRepairCapOpenEnds(LmSurface s, const LmRepairOptions *opt, LmRepairCap **caps, LmInt *ncaps);
/* LmRepairRemoveHandles - on a closed manifold surface, repeatedly find short non-separating loops
   (Dijkstra trees from a net of base points + greedy homology basis of the tree-cotree decomposition,
   Erickson & Whittlesey 2005), cut along those shorter than maxlen and cap both sides.  Output: handles
   removed (PetscMalloc'ed, caller frees) and their number. */
PETSC_EXTERN PetscErrorCode LmRepairRemoveHandles(LmSurface s, double maxlen, LmRepairHandle **handles, LmInt *nhandles);
/* LmRepairFindSelfIntersections - pairs of non-adjacent triangles that intersect.  Outputs: count, and up to
   maxlist entries in list (may be NULL). */
/* nskip/skip: tags of planar caps made by repair itself; pairs inside one of them are not tested (they are
   a planar triangulation built with exact predicates), pairs across tags are. */
/* nthreads: threads of the search (the result does not depend on it). */
PETSC_EXTERN PetscErrorCode LmRepairFindSelfIntersections(LmSurface s, LmInt nskip, const LmInt *skip, LmInt nthreads, LmInt maxlist, LmInt *count, LmRepairIntersection *list);

#endif
