/* lumen volume meshing: boundary layers (src/layers) + a TetGen core, as one pipeline object.
 *
 *   LmVolumeMesher vm;  LmVolume v;
 *   LmVolumeMesherCreate(&vm); LmVolumeMesherSetFromOptions(vm);   (-volume_*, -bl_*)
 *   LmVolumeMesherApply(vm, capped_surface, &v);  LmVolumeMesherReportView(vm);
 *
 * The result has regions LM_REGION_FLUID_LAYER ("fluid_layer"), LM_REGION_FLUID_CORE ("fluid_core") and
 * with -bl_wall LM_REGION_WALL_SOLID ("wall_solid"); boundary faces tagged wall / inlet / outlet_k (the
 * input surface's tags), outward.  Nothing here is collective.
 */
#ifndef LUMEN_VOLUME_H
#define LUMEN_VOLUME_H

#include "lmmesh.h"
#include "lmlayers.h"
#include "lmsizefield.h"

typedef struct {
  double      size;       /* uniform core target edge length (0: none; set by -volume_size through the size field) */
  LmSizeField size_field; /* core target sizes h(x) (NULL: none); -volume_size, -volume_size_radius f, ... */
  double      grading;    /* -volume_grading g: core sizes change at most by (g - 1) per unit distance from
                             the core boundary's edge length to the target (default 1.3) */
  double    ratio;       /* -volume_quality: TetGen radius-edge bound (default 1.3) */
  double    mindihedral; /* -volume_min_dihedral: TetGen dihedral bound in degrees (default 12) */
  double    maxdihedral; /* -volume_max_dihedral: TetGen's optimisation target, largest dihedral (default 150) */
  PetscBool no_layers;   /* -volume_no_layers: fill the surface directly (no boundary layers) */
  PetscBool verbose;     /* -volume_verbose: TetGen statistics */
  char      tetgen[64];  /* -volume_tetgen: extra TetGen switches (e.g. "O10/7"), appended */
  double    check_dihedral; /* -volume_check_dihedral: LmVolumeMesherApply fails (PETSC_ERR_USER_INPUT, naming the
                               place) when the core's smallest dihedral is below this many degrees (default 10;
                               0: no check) */
} LmVolumeOptions;

typedef struct {
  LmLayersReport layers;       /* when layers were made */
  LmInt          ncore, nlayer, nsolid; /* cells by region */
  LmInt          np;
  double         core_min_dihedral, core_max_dihedral; /* degrees, over the core tets */
  double         min_volume6;  /* smallest 6V over all tets (and prism corners) */
  LmInt          nnonpositive; /* cells with 6V <= 0 */
  double         time_layers, time_core; /* seconds */
  double         cap_flatten;  /* largest distance a cap point was moved onto its cap's plane */
} LmVolumeReport;

/* Conformity of a volume mesh (faces of tets and prisms, matched by their sorted vertices). */
typedef struct {
  LmInt nfaces_interior;   /* faces shared by exactly two cells */
  LmInt nfaces_boundary;   /* faces of one cell */
  LmInt nfaces_overshared; /* faces of more than two cells (non-conforming) */
  LmInt nboundary_untagged;/* one-cell faces that are not among v's boundary faces */
  LmInt ntagged_interior;  /* tagged boundary faces that are not one-cell faces (interfaces excluded: 0 unless asked) */
  LmInt nnonpositive;      /* cells with a non-positive volume (tets) or corner Jacobian (prisms) */
  double min_dihedral, max_dihedral; /* over the tets of `region` (or all when region < 0), degrees */
} LmVolumeConformity;

typedef struct _p_LmVolumeMesher *LmVolumeMesher;

/* LmVolumeMesherCreate - pipeline with defaults (5 layers, thickness 0.1 R).  Not collective. */
PETSC_EXTERN PetscErrorCode LmVolumeMesherCreate(LmVolumeMesher *vm);
PETSC_EXTERN PetscErrorCode LmVolumeMesherDestroy(LmVolumeMesher *vm);
/* LmVolumeMesherSetFromOptions - -volume_* here and -bl_* (LmLayersSetFromOptions). */
PETSC_EXTERN PetscErrorCode LmVolumeMesherSetFromOptions(LmVolumeMesher vm);
/* LmVolumeMesherGetOptions - the option structs, to set fields programmatically. */
PETSC_EXTERN PetscErrorCode LmVolumeMesherGetOptions(LmVolumeMesher vm, LmVolumeOptions **vo, LmLayersOptions **lo);
/* LmVolumeMesherApply - meshes the volume inside the closed, capped, outward surface s (wall tagged
   LM_TAG_WALL, caps with other tags; s is not modified: a copy is meshed whose cap points, rims included,
   are first projected on their cap's plane, so the caps are planar to rounding).  Output: a new
   volume *v (caller destroys).  Errors: PETSC_ERR_USER_INPUT when s is unsuitable (no valid layer
   direction, a crossing or degenerate core boundary) or when the core's smallest dihedral angle stays
   below -volume_check_dihedral (the message names the place and the boundary triangles there, which
   TetGen must keep: a needle or a fold of the surface); the report then still holds the figures. */
PETSC_EXTERN PetscErrorCode LmVolumeMesherApply(LmVolumeMesher vm, LmSurface s, LmVolume *v);
PETSC_EXTERN PetscErrorCode LmVolumeMesherGetReport(LmVolumeMesher vm, LmVolumeReport *r);
PETSC_EXTERN PetscErrorCode LmVolumeMesherReportView(LmVolumeMesher vm);

/* LmCoreFill - fills the closed outward surface b (points may be unused; its xyz are b's points) with
   tetrahedra by TetGen, the boundary triangles preserved exactly (-Y), and appends them to v: b's
   points are v's points 0..b->np-1 (v->np >= b->np, same coordinates), TetGen's new points are
   appended.  Sizes: the mean edge length h_b at each boundary point; without a target (o->size_field
   NULL and o->size 0) TetGen interpolates them inside (-m).  With a target h_t(x) (the size field, or
   the uniform o->size) the core is graded: a first TetGen pass gives a background mesh whose points
   get h(x) = h_t(b) clamped to [h_b - (g - 1) d(x), h_b + (g - 1) d(x)], b the boundary point nearest
   to x along the background edges (Dijkstra), d that distance, g = o->grading; the final TetGen pass interpolates h in it.  Before TetGen the boundary is checked (closed, manifold, oriented, no
   degenerate triangle, no crossing pair: the error names the triangles and a point).  Region: region. */
PETSC_EXTERN PetscErrorCode LmCoreFill(LmSurface b, const LmVolumeOptions *o, LmInt region, LmVolume v);

/* LmTetGenFill - the TetGen call (tetgen_bridge.cxx): points xyz[3*np], boundary triangles tri[3*ntri]
   (0-based), optional sizes size[np] (NULL: none), radius-edge bound ratio, dihedral bound mindihedral
   (degrees), optimisation bound maxdihedral (degrees, 0: TetGen's default), largest tet volume maxvol (0: none), extra switches appended (NULL: none).  Output (PetscMalloc'd): *npout points xyzout
   (the first np are the input points, unchanged), *ntet tets tet[4*ntet] positively oriented.
   TetGen failures become errors naming the cause (self-intersection, small feature, ...). */
PETSC_EXTERN PetscErrorCode LmTetGenFill(LmInt np, const double *xyz, const double *size, LmInt ntri, const LmInt *tri, double ratio, double mindihedral, double maxdihedral, double maxvol, const char *extra, PetscBool verbose, LmInt *npout, double **xyzout, LmInt *ntet, LmInt **tet);
/* LmTetGenFillBackground - LmTetGenFill with a background mesh (TetGen's -m with a bgmesh): nbg points
   bgxyz[3*nbg] carrying target sizes bgsize[nbg], nbgtet tets bgtet[4*nbgtet] (0-based) covering the
   domain; TetGen interpolates the sizes linearly in them for every point it places (nbg = 0: as
   LmTetGenFill).  Not collective. */
PETSC_EXTERN PetscErrorCode LmTetGenFillBackground(LmInt np, const double *xyz, const double *size, LmInt ntri, const LmInt *tri, LmInt nbg, const double *bgxyz, const double *bgsize, LmInt nbgtet, const LmInt *bgtet, double ratio, double mindihedral, double maxdihedral, double maxvol, const char *extra, PetscBool verbose, LmInt *npout, double **xyzout, LmInt *ntet, LmInt **tet);

/* LmVolumeImproveSlivers - sliver removal by vertex relocation (sliver.c): points with index >= nfixed
   move to raise the smallest dihedral angle of the tets of `region` towards target degrees; every tet
   stays positive.  Output: *nleft tets still below target, *worst the smallest angle (both may be NULL). */
PETSC_EXTERN PetscErrorCode LmVolumeImproveSlivers(LmVolume v, LmInt region, LmInt nfixed, double target, LmInt *nleft, double *worst);

/* LmVolumeComputeConformity - face matching and validity of v (see LmVolumeConformity); dihedral
   angles over the tets of region (all when region < 0). */
PETSC_EXTERN PetscErrorCode LmVolumeComputeConformity(LmVolume v, LmInt region, LmVolumeConformity *c);

#endif
