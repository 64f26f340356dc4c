/* lumen boundary layers: advancing-layer extrusion of a capped vessel surface.
 *
 * Input: a closed, outward-oriented, capped surface whose triangles are tagged LM_TAG_WALL (the vessel
 * wall) or a cap tag (inlet, outlet_k, each cap planar).  Output: the layer cells (prisms, or three
 * tetrahedra each) between the wall and an inner front, the boundary faces they put on the wall and on
 * the caps (a conforming ring of layer faces per cap), and the "core boundary": the innermost front plus
 * the inner part of each cap (the cap triangulation shrunk in its own plane), closed and outward, which
 * the core mesher (src/volume) fills.  Optionally also an outward stack meshing the vessel wall.
 *
 * Steps (one file each): normals.c (directions), extrude.c (heights, positions, cells), collide.c
 * (collisions and local shrinking, self-intersection search), prism_split.c (prism -> 3 tets).
 * Options (-bl_*) are read by LmLayersSetFromOptions.  Nothing here is collective.
 */
#ifndef LUMEN_LAYERS_H
#define LUMEN_LAYERS_H

#include "lmmesh.h"

/* Face tags added with -bl_wall: the outer wall surface, and the solid ring of cap tag c on its cap. */
#define LM_TAG_WALL_OUTER 99
#define LM_TAG_SOLID_CAP0 100

typedef struct {
  LmInt     nlayers;          /* -bl_layers N (default 5) */
  double    first;            /* -bl_first h0: first layer height (0: derived from the thickness) */
  double    growth;           /* -bl_growth g (default 1.2) */
  double    thickness;        /* -bl_thickness t: total stack thickness (0: unused) */
  double    thickness_radius; /* -bl_thickness_radius f: thickness = f * local radius (0: unused) */
  double    thickness_re;     /* -bl_thickness_re Re: thickness = D / sqrt(Re), D local diameter (0: unused) */
  double    wall;             /* -bl_wall t: also extrude outward by t as region wall_solid (0: no) */
  LmInt     wall_layers;      /* -bl_wall_layers M (default 2) */
  PetscBool keep_prisms;      /* -bl_keep_prisms: keep prisms (default: 3 tets each) */
  LmInt     smooth;           /* -bl_smooth: constrained smoothing passes of the directions (default 10) */
  double    max_deviation;    /* -bl_max_deviation: bound (degrees) between direction and face normals (default 70) */
  double    min_ratio;        /* -bl_min_ratio: smallest accepted 6V/(2 A h) of a layer tet (default 0.05) */
  char      directions[PETSC_MAX_PATH_LEN]; /* -bl_directions FILE: one "dx dy dz" line per surface point */
} LmLayersOptions;

typedef struct {
  LmInt  nwall;            /* wall vertices */
  LmInt  nfull;            /* wall vertices carrying the full stack (scale >= 0.999) */
  double full_fraction;    /* nfull / nwall */
  double min_scale;        /* smallest stack fraction kept at a vertex */
  double where_min[3];     /* where it is */
  LmInt  nreduced;         /* nwall - nfull */
  double reduced_bbox[6];  /* box of the vertices with a reduced stack (empty if none) */
  double thickness_min, thickness_max; /* requested total thickness over the wall */
  double first_min, first_max;         /* resulting first-layer height */
  double min_direction_cos;            /* worst cos(direction, incident face normal) */
  double min_cell_ratio;               /* worst 6V/(2 A h) over layer tets (1 for a right prism) */
  LmInt  ncells;           /* layer cells (tets or prisms) */
  LmInt  iterations;       /* collision passes */
  LmInt  nreach;           /* wall vertices whose stack started reduced: the ray along the direction meets the
                              surface within 1/0.45 of the thickness (narrow gap, crotch) */
  LmInt  nshrink_flat, nshrink_cross, nshrink_cap; /* shrink events (vertex x pass) by cause: a flat or
                              inverted layer cell, a front crossing, a folded inner cap */
  LmInt  nflat_accepted;   /* layer cells whose own directions cannot reach -bl_min_ratio at any height (a
                              strongly folded wall point on a coarse surface): held to half their vanishing-
                              height ratio instead of shrinking the stack to nothing */
  LmInt  wall_nfull;       /* with -bl_wall: wall vertices with the full outward stack */
  double wall_min_scale;   /* with -bl_wall: smallest outward stack fraction */
  double cap_kappa_before, cap_kappa_after; /* smallest kappa of the inner cap triangles before and after their
                              flips and smoothing in the cap planes (1 when there are no caps) */
} LmLayersReport;

typedef struct _p_LmLayers *LmLayers;

/* LmLayersCreate - layer generator with default options.  Output: bl.  Not collective. */
PETSC_EXTERN PetscErrorCode LmLayersCreate(LmLayers *bl);
/* LmLayersDestroy - frees bl (and the results it holds) and sets it to NULL. */
PETSC_EXTERN PetscErrorCode LmLayersDestroy(LmLayers *bl);
/* LmLayersSetFromOptions - reads -bl_* (with an optional extra prefix) inside PetscOptionsBegin/End;
   absurd values (N < 1, growth <= 0, negative heights) are errors naming the option. */
PETSC_EXTERN PetscErrorCode LmLayersSetFromOptions(LmLayers bl);
/* LmLayersGetOptions - the options struct, to set fields programmatically (before LmLayersApply). */
PETSC_EXTERN PetscErrorCode LmLayersGetOptions(LmLayers bl, LmLayersOptions **opt);

/* LmLayersApply - extrudes the layers of the capped surface s (not modified).
   Output: vol (created here) holds all points (the surface's points first, with the same numbering;
   cap-interior points moved in their cap plane), the layer cells (region LM_REGION_FLUID_LAYER, and
   LM_REGION_WALL_SOLID with -bl_wall), boundary faces: the wall triangles (tag LM_TAG_WALL, or the outer
   wall surface with -bl_wall), the layer faces on each cap (the cap's tag); core (created here) is the
   core boundary, a closed outward surface over the same point numbering as vol (all of vol's points
   copied), its triangles tagged LM_TAG_WALL (front) or with the cap's tag (inner cap part).
   With 0 layers (-bl_layers 0 is rejected, but see LmVolumeMesher) nothing is extruded.
   Errors name s->name and the place (a vertex, a cap) when no valid stack exists. */
PETSC_EXTERN PetscErrorCode LmLayersApply(LmLayers bl, LmSurface s, LmVolume *vol, LmSurface *core);
/* LmLayersGetReport - figures of the last LmLayersApply. */
PETSC_EXTERN PetscErrorCode LmLayersGetReport(LmLayers bl, LmLayersReport *r);
/* LmLayersReportView - prints the report (one paragraph) on PETSC_COMM_SELF. */
PETSC_EXTERN PetscErrorCode LmLayersReportView(const LmLayersReport *r);

/* LmPrismSplit - splits prism p (a,b,c,d,e,f; lmmesh.h order) into three tetrahedra tets[12] by the
   global-vertex-index rule (Dompierre, Labbe, Vallet, Camarero, "How to subdivide pyramids, prisms and
   hexahedra into tetrahedra", IMR 1999): each quad face is cut by the diagonal through its smallest
   index, so two prisms sharing a quad cut it the same way.  Tets are positive when the prism is valid
   (checked by the caller).  Not collective. */
PETSC_EXTERN void LmPrismSplit(const LmInt p[6], LmInt tets[12]);
/* LmQuadSplit - cuts quad q (cyclic) into two triangles tris[6] by the diagonal through its smallest
   index (the rule LmPrismSplit uses), keeping the quad's orientation. */
PETSC_EXTERN void LmQuadSplit(const LmInt q[4], LmInt tris[6]);
/* LmVolumeSplitPrisms - replaces every prism of v by three tets (same region) and every boundary quad
   by two triangles (same tag), by the rules above. */
PETSC_EXTERN PetscErrorCode LmVolumeSplitPrisms(LmVolume v);

/* LmSurfaceFindIntersection - searches triangles of s for a pair that intersect (AABB tree, exact
   orientation signs; pairs sharing a vertex are skipped; when base != NULL, pairs whose vertices share a
   base[] value are also skipped).  Output: *t1 = *t2 = -1 when none, else the first pair found and a
   point of their intersection in where[3].  Not collective. */
PETSC_EXTERN PetscErrorCode LmSurfaceFindIntersection(LmSurface s, const LmInt *base, LmInt *t1, LmInt *t2, double where[3]);

#endif
