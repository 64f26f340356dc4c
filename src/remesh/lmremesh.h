/* lumen remesh: isotropic (or size-field graded) surface remeshing by discrete parametrization.
 *
 * Marchandise, Compère, Willemet, Bricteux, Remacle, "Quality surface meshing using discrete
 * parametrizations" / the Gmsh biological-flows paper (/work/shared/000_d89b93aaa84e89fa.txt), eqs. 1-7:
 * the surface is cut into disc-like patches of moderate aspect ratio, each patch is mapped onto the
 * plane by a discrete harmonic map (eq. 2, 6) or a least-squares conformal map (eq. 3, 5), meshed in
 * the parameter plane with the metric the map induces times the 3D size field, and mapped back.
 *
 * Usage:
 *   LmRemesh r;
 *   LmRemeshCreate(PETSC_COMM_SELF, &r);
 *   LmRemeshSetFromOptions(r);            // -remesh_* options
 *   LmRemeshApply(r, in, &out);           // in: a welded, oriented surface; out: new surface
 *   LmRemeshGetReport(r, &rep); LmRemeshView(r, PETSC_VIEWER_STDOUT_SELF);
 *   LmRemeshDestroy(&r);
 * Not collective: everything runs on the calling rank. */
#ifndef LUMEN_REMESH_H
#define LUMEN_REMESH_H

#include "lmmesh.h"
#include <petscviewer.h>

typedef enum { LM_REMESH_MAP_CONFORMAL = 0, LM_REMESH_MAP_HARMONIC = 1 } LmRemeshMap;
typedef enum { LM_REMESH_MESHER_FRONTAL = 0, LM_REMESH_MESHER_DELAUNAY = 1 } LmRemeshMesher;

/* What LmRemeshApply did (filled by Apply; see LmRemeshView). */
typedef struct {
  LmInt  npatches;          /* patches meshed */
  LmInt  npatches_genus0;   /* patches verified genus 0 with one boundary loop */
  double aspect_max;        /* largest patch aspect ratio pi D^2/(4A) */
  LmInt  naspect_over;      /* patches above the bound -remesh_aspect ... */
  LmInt  naspect_small;     /* ... of which too small to split (under 8 h^2 or 16 input triangles) */
  LmInt  nfold_splits;      /* patches split again because their map folded */
  LmInt  npositive;         /* harmonic map: patches whose cotangent map folded, mapped with the weights
                               made positive (a convex-combination map, one-to-one) */
  LmInt  nfallback;         /* patches that fell back to the Tutte (uniform-weight) harmonic map */
  LmInt  nfolded_final;     /* folded parameter-plane triangles left (0 = all maps one-to-one) */
  double distortion_max;    /* worst area distortion ratio max/min (3D area / uv area) over patches */
  LmInt  ntri_in, ntri_out, np_out;
  double h;                 /* target edge length used */
  double kappa_min, kappa_mean; /* eq. 7 quality of the output */
  double smooth_move;       /* largest distance -remesh_smooth moved the input */
  double dist_max;          /* two-sided distance estimate between output vertices/input and back */
  LmInt  nswaps;
  double t_partition, t_map, t_mesh, t_optimise, t_total; /* seconds (wall) */
  double c_partition, c_map, c_mesh, c_optimise, c_total; /* seconds (CPU time of the process) */
  double t_sizefield, c_sizefield; /* of which the size field build (wall, CPU); not in t/c_partition */
  LmInt  nthreads;          /* threads that mapped and meshed the patches (-remesh_threads) */
} LmRemeshReport;

typedef struct _p_LmRemesh *LmRemesh;

/* LmRemeshCreate - a remesher with defaults (conformal map, frontal mesher, 5000 triangles).
   Input: comm (only PETSC_COMM_SELF is used).  Output: r.  Not collective. */
PETSC_EXTERN PetscErrorCode LmRemeshCreate(MPI_Comm comm, LmRemesh *r);
/* LmRemeshSetFromOptions - reads -remesh_map harmonic|conformal, -remesh_mesher frontal|delaunay,
   -remesh_triangles N, -remesh_size h, -remesh_size_radius f, -remesh_size_curvature n,
   -remesh_size_min, -remesh_size_max, -remesh_gradation g, -remesh_aspect a, -remesh_smooth k,
   -remesh_optimise k.  Errors name the option on absurd values.  Not collective. */
PETSC_EXTERN PetscErrorCode LmRemeshSetFromOptions(LmRemesh r);
PETSC_EXTERN PetscErrorCode LmRemeshSetMap(LmRemesh r, LmRemeshMap map);
PETSC_EXTERN PetscErrorCode LmRemeshSetMesher(LmRemesh r, LmRemeshMesher mesher);
/* LmRemeshSetTargetTriangles - aim at about n output triangles (uniform size). */
PETSC_EXTERN PetscErrorCode LmRemeshSetTargetTriangles(LmRemesh r, LmInt n);
/* LmRemeshSetSize - uniform target edge length h (overrides the triangle target). */
PETSC_EXTERN PetscErrorCode LmRemeshSetSize(LmRemesh r, double h);
/* LmRemeshApply - remesh `in` (welded, consistently oriented; tags kept as patch boundaries; open
   boundary loops stay open).  Output: a new surface *out (caller destroys) with the same tags.
   Not collective. */
PETSC_EXTERN PetscErrorCode LmRemeshApply(LmRemesh r, LmSurface in, LmSurface *out);
/* LmRemeshGetReport - the report of the last Apply (copied into *rep). */
PETSC_EXTERN PetscErrorCode LmRemeshGetReport(LmRemesh r, LmRemeshReport *rep);
/* LmRemeshView - prints the report (patches, genus, aspect, map, folds, triangles, kappa, distance,
   time per stage). */
PETSC_EXTERN PetscErrorCode LmRemeshView(LmRemesh r, PetscViewer v);
PETSC_EXTERN PetscErrorCode LmRemeshDestroy(LmRemesh *r);

/* LmSurfaceKappa - triangle quality kappa = 4 sin a sin b sin c / (sin a + sin b + sin c) = 2 r/R (eq. 7):
   min and mean over the surface (either may be NULL).  Not collective. */
PETSC_EXTERN PetscErrorCode LmSurfaceKappa(LmSurface s, double *kmin, double *kmean);
/* LmSurfaceWeld - merge points with identical coordinates (exact), drop degenerate triangles that
   reference one point twice.  Output: number of points merged (may be NULL). */
PETSC_EXTERN PetscErrorCode LmSurfaceWeldExact(LmSurface s, LmInt *nmerged);

#endif
